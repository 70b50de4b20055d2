"""Extra HTTP routes that other modules plug into web_video_server (standard library only).

The streaming server owns `/`, `/stream`, `/snapshot` and `/stream_viewer`. Other pages (for
example the live tuning page at `/tune`) register a handler for a path prefix; the server calls
it for GET and POST requests whose path is the prefix or lies below it ("/tune", "/tune/api/x").

    from web_video_server import routes
    routes.register("/tune", handle_tune, changes_state=True)

    def handle_tune(request):            # called on the server's request thread
        return routes.Response(200, "text/html; charset=utf-8", b"<html>...</html>")

`changes_state=True` marks routes whose POST requests change the robot (parameters, services):
when the server is bound to an address other than loopback, those POSTs need the server's access
token; the server checks it before the handler runs, so handlers need not.
"""
import threading


class Request:
    """One HTTP request as a route handler sees it.

    method: "GET" or "POST"; path: the URL path ("/tune/api/set"); query: dict name -> list of
    values (urllib.parse.parse_qs); headers: dict of lower-case header names -> value;
    body: bytes (POST body, already length-limited by the server; b"" for GET);
    client_address: (host, port).
    """

    def __init__(self, method, path, query, headers, body=b"", client_address=("", 0)):
        self.method = method
        self.path = path
        self.query = query
        self.headers = headers
        self.body = body
        self.client_address = client_address


class Response:
    """What a handler returns: status code, content type, body bytes, extra (name, value) headers."""

    def __init__(self, status=200, content_type="text/html; charset=utf-8", body=b"", headers=()):
        self.status = status
        self.content_type = content_type
        self.body = body if isinstance(body, bytes) else body.encode("utf-8")
        self.headers = list(headers)


_lock = threading.Lock()
_routes = {}  # prefix -> (handler, changes_state)


def register(prefix, handler, changes_state=False):
    """Serve `prefix` (and every path below it) with handler(Request) -> Response."""
    if not prefix.startswith("/") or prefix == "/":
        raise ValueError("a route prefix is a path below /, e.g. /tune: %r" % prefix)
    with _lock:
        _routes[prefix.rstrip("/")] = (handler, bool(changes_state))


def unregister(prefix):
    with _lock:
        _routes.pop(prefix.rstrip("/"), None)


def find(path):
    """(handler, changes_state) of the longest registered prefix covering `path`, else None."""
    path = path.rstrip("/") or "/"
    with _lock:
        best = None
        for prefix, entry in _routes.items():
            if path == prefix or path.startswith(prefix + "/"):
                if best is None or len(prefix) > len(best[0]):
                    best = (prefix, entry)
    return best[1] if best else None
