"""net_check: finds the classic faults of ROS on several machines and says how to fix each.

    rosrun workshop net_check                      # environment, master, clock, every topic
    rosrun workshop net_check --topic camera/image_raw/compressed --topic cmd_vel

Each finding is one line, `OK`, `WARN` or `FAIL`, the check's name, what was found and, for a
fault, `-> fix: ...`. Exit status 1 when any check FAILs. The checks:
  env      ROS_MASTER_URI set; ROS_IP / ROS_HOSTNAME set (needed as soon as the master is on
           another machine) and an address of this machine / a name that resolves to one
  master   the master's host resolves and its XML-RPC port answers
  clock    this machine's clock against the master machine's (from the HTTP Date of its
           answers), big enough to break the image-stamp staleness checks
  topic    per topic: each publisher's advertised address resolves and is reachable from here,
           and a message arrives (the ROS_IP trap: `rostopic list` shows the topic, no data
           ever comes); with a header, its stamp's age (a clock offset to the publisher)
No rospy: plain XML-RPC to the master and the nodes and a TCPROS connection of our own, so it
also runs where the ROS environment itself is what is broken.
"""
import argparse
import email.utils
import http.client
import ipaddress
import json
import os
import socket
import struct
import threading
import time
import xmlrpc.client
from urllib.parse import urlparse

CALLER_ID = "/net_check_%d" % os.getpid()
CLOCK_WARN_S = 0.2    # a visible share of a 1 s staleness limit (AI_driver's stale_timeout_s)
CLOCK_FAIL_S = 0.5    # with ~0.2 s of transport and processing, a 1 s limit is then at risk
DEFAULT_TIMEOUT_S = 2.0
MAX_TOPICS = 40


class Finding:
    """One line of the report: level ok | warn | fail, the check, what was found, the fix."""

    def __init__(self, level, check, text, fix=""):
        self.level, self.check, self.text, self.fix = level, check, text, fix

    def line(self):
        out = "%-4s %-6s %s" % (self.level.upper(), self.check, self.text)
        return out + ("  -> fix: " + self.fix if self.fix else "")

    def as_dict(self):
        return {"level": self.level, "check": self.check, "text": self.text, "fix": self.fix}

    def __repr__(self):
        return "Finding(%s)" % self.line()


# --- addresses ----------------------------------------------------------------------------------
def is_ip(text):
    try:
        ipaddress.ip_address(text)
        return True
    except ValueError:
        return False


def is_loopback(host):
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def resolve(host):
    """Addresses the name resolves to here (IPv4 first), [] when it does not resolve."""
    try:
        infos = socket.getaddrinfo(host, None, proto=socket.IPPROTO_TCP)
    except (socket.gaierror, UnicodeError, OSError):
        return []
    addrs = []
    for family, _, _, _, sockaddr in sorted(infos, key=lambda i: i[0] != socket.AF_INET):
        if sockaddr[0] not in addrs:
            addrs.append(sockaddr[0])
    return addrs


def is_local_address(ip):
    """True when ip is an address of this machine (the kernel lets us bind to it)."""
    family = socket.AF_INET6 if ":" in ip else socket.AF_INET
    try:
        with socket.socket(family, socket.SOCK_DGRAM) as s:
            s.bind((ip, 0))
        return True
    except OSError:
        return False


def route_source(host, port):
    """The local address this machine uses to reach host (no packet is sent), or None."""
    addrs = resolve(host)
    if not addrs:
        return None
    family = socket.AF_INET6 if ":" in addrs[0] else socket.AF_INET
    try:
        with socket.socket(family, socket.SOCK_DGRAM) as s:
            s.connect((addrs[0], port or 9))
            return s.getsockname()[0]
    except OSError:
        return None


def parse_uri(uri):
    """'http://host:port/' -> (host, port); ValueError for anything else."""
    parsed = urlparse(uri or "")
    if parsed.scheme != "http" or not parsed.hostname or not parsed.port:
        raise ValueError("%r is not http://<host>:<port>" % (uri,))
    return parsed.hostname, parsed.port


def tcp_probe(host, port, timeout_s):
    """None when a TCP connection opens, else the reason in a few words."""
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return None
    except socket.timeout:
        return "no answer within %.1f s" % timeout_s
    except ConnectionRefusedError:
        return "connection refused (nothing listens on port %d)" % port
    except socket.gaierror:
        return "the name %s does not resolve here" % host
    except OSError as exc:
        return exc.strerror or str(exc)


# --- environment ---------------------------------------------------------------------------------
def check_env(env, master_host=None, master_port=None):
    """Findings about ROS_MASTER_URI, ROS_IP and ROS_HOSTNAME of this shell."""
    out = []
    uri = env.get("ROS_MASTER_URI", "")
    remote_master = False
    if not uri:
        out.append(Finding("fail", "env", "ROS_MASTER_URI is not set",
                           "export ROS_MASTER_URI=http://<master-ip>:11311 (the robot's address)"))
    else:
        try:
            master_host, master_port = parse_uri(uri)
        except ValueError as exc:
            out.append(Finding("fail", "env", "ROS_MASTER_URI: %s" % exc,
                               "export ROS_MASTER_URI=http://<master-ip>:11311"))
        else:
            addrs = resolve(master_host)
            remote_master = bool(addrs) and not any(is_loopback(a) or is_local_address(a)
                                                    for a in addrs)
    here = route_source(master_host, master_port) if remote_master else None
    suggest = here or "<this machine's address>"
    ros_ip, ros_hostname = env.get("ROS_IP", ""), env.get("ROS_HOSTNAME", "")
    if ros_ip:
        if not is_ip(ros_ip):
            out.append(Finding("fail", "env", "ROS_IP=%s is not an IP address" % ros_ip,
                               "export ROS_IP=%s (or use ROS_HOSTNAME for a name)" % suggest))
        elif not is_local_address(ros_ip):
            out.append(Finding("fail", "env", "ROS_IP=%s is not an address of this machine: other "
                               "nodes are told to connect there and never reach this one" % ros_ip,
                               "export ROS_IP=%s" % suggest))
        elif remote_master and is_loopback(ros_ip):
            out.append(Finding("fail", "env", "ROS_IP=%s is loopback but the master is on another "
                               "machine, which cannot reach this one there" % ros_ip,
                               "export ROS_IP=%s" % suggest))
        elif here and here != ros_ip:
            out.append(Finding("warn", "env", "ROS_IP=%s is an address of this machine, but it "
                               "reaches the master from %s: the master's network may not reach "
                               "%s (two network interfaces?)" % (ros_ip, here, ros_ip),
                               "export ROS_IP=%s" % here))
        else:
            out.append(Finding("ok", "env", "ROS_IP=%s is an address of this machine" % ros_ip))
        if ros_hostname:
            out.append(Finding("warn", "env", "both ROS_IP and ROS_HOSTNAME are set; ROS_IP wins",
                               "unset ROS_HOSTNAME"))
    elif ros_hostname:
        addrs = resolve(ros_hostname)
        if not addrs:
            out.append(Finding("fail", "env", "ROS_HOSTNAME=%s does not resolve on this machine "
                               "(nor, probably, on the others)" % ros_hostname,
                               "export ROS_IP=%s instead (or add the name to /etc/hosts everywhere)"
                               % suggest))
        elif not any(is_local_address(a) for a in addrs):
            out.append(Finding("fail", "env", "ROS_HOSTNAME=%s resolves to %s, not an address of "
                               "this machine" % (ros_hostname, ", ".join(addrs)),
                               "export ROS_IP=%s" % suggest))
        elif remote_master and all(is_loopback(a) for a in addrs):
            out.append(Finding("fail", "env", "ROS_HOSTNAME=%s resolves to loopback (%s) here; "
                               "the master's machine cannot use it" % (ros_hostname, addrs[0]),
                               "export ROS_IP=%s" % suggest))
        else:
            out.append(Finding("ok", "env", "ROS_HOSTNAME=%s resolves to %s"
                               % (ros_hostname, ", ".join(addrs))))
    else:
        name = socket.gethostname()
        if remote_master:
            out.append(Finding("fail", "env", "ROS_IP and ROS_HOSTNAME are unset: other machines "
                               "are told to reach this one as %r, a name they usually cannot "
                               "resolve" % name, "export ROS_IP=%s" % suggest))
        else:
            out.append(Finding("warn", "env", "ROS_IP and ROS_HOSTNAME are unset: fine on one "
                               "machine, not once another machine joins",
                               "export ROS_IP=<this machine's address> (127.0.0.1 for one machine)"))
    if uri and not any(f.check == "env" and f.text.startswith("ROS_MASTER_URI") for f in out):
        out.insert(0, Finding("ok", "env", "ROS_MASTER_URI=%s%s" % (
            uri, " (on another machine)" if remote_master else "")))
    return out


# --- master and clock ------------------------------------------------------------------------------
class TimedTransport(xmlrpc.client.Transport):
    """XML-RPC over HTTP with a timeout that also keeps the answer's Date header."""

    def __init__(self, timeout_s):
        super().__init__()
        self.timeout_s = timeout_s
        self.last_date = None

    def make_connection(self, host):
        conn = super().make_connection(host)
        conn.timeout = self.timeout_s
        return conn

    def parse_response(self, response):
        self.last_date = response.getheader("Date")
        return super().parse_response(response)


def master_proxy(uri, timeout_s):
    transport = TimedTransport(timeout_s)
    return xmlrpc.client.ServerProxy(uri, transport=transport), transport


def check_master(uri, timeout_s=DEFAULT_TIMEOUT_S):
    """(findings, system state or None): the master resolves, answers, and what it knows."""
    try:
        host, port = parse_uri(uri)
    except ValueError as exc:
        return [Finding("fail", "master", "cannot check the master: %s" % exc,
                        "export ROS_MASTER_URI=http://<master-ip>:11311")], None
    if not resolve(host):
        return [Finding("fail", "master", "the master's host %s does not resolve here" % host,
                        "use its IP address: export ROS_MASTER_URI=http://<robot-ip>:%d" % port)], None
    why = tcp_probe(host, port, timeout_s)
    if why:
        return [Finding("fail", "master", "master %s unreachable: %s" % (uri, why),
                        "start roscore on the robot (or the master's machine), check that this "
                        "machine can ping %s, and that ROS_MASTER_URI names that machine" % host)], None
    proxy, _ = master_proxy(uri, timeout_s)
    try:
        code, msg, state = proxy.getSystemState(CALLER_ID)
    except (OSError, xmlrpc.client.Error, http.client.HTTPException) as exc:
        return [Finding("fail", "master", "port %d of %s answers but not as a ROS master: %s"
                        % (port, host, exc), "check the port of ROS_MASTER_URI (roscore: 11311)")], None
    if code != 1:
        return [Finding("fail", "master", "master refused getSystemState: %s" % msg,
                        "restart roscore")], None
    pubs = state[0]
    nodes = set(n for _, ns in pubs for n in ns)
    return [Finding("ok", "master", "master %s answers: %d topics, %d publishing nodes"
                    % (uri, len(pubs), len(nodes)))], state


def _date_s(header):
    parsed = email.utils.parsedate_to_datetime(header) if header else None
    return parsed.timestamp() if parsed is not None else None


def master_clock_offset(uri, timeout_s=DEFAULT_TIMEOUT_S, clock=time.time, max_wait_s=1.6):
    """(offset s, uncertainty s): master machine's clock minus ours, or (None, reason).

    The master's HTTP answers carry a Date with whole seconds. Asking again and again until
    that second ticks over pins the master's clock at the tick: the offset is then known to
    about the round-trip time (typically < 10 ms) instead of a second."""
    proxy, transport = master_proxy(uri, timeout_s)
    prev = None   # (sent at, received at, Date s)
    deadline = clock() + max_wait_s
    while clock() < deadline:
        sent = clock()
        try:
            proxy.getPid(CALLER_ID)
        except (OSError, xmlrpc.client.Error, http.client.HTTPException) as exc:
            return None, "master did not answer: %s" % exc
        received = clock()
        date = _date_s(transport.last_date)
        if date is None:
            return None, "the master's answers carry no Date header"
        if prev is not None and date > prev[2]:
            # the master's clock reached `date` between our previous send and this receive
            lo, hi = prev[0], received
            return date - (lo + hi) / 2.0, (hi - lo) / 2.0
        prev = (sent, received, date)
        time.sleep(0.01)
    return None, "the master's Date never ticked over within %.1f s" % max_wait_s


def check_clock(uri, timeout_s=DEFAULT_TIMEOUT_S):
    offset, err = master_clock_offset(uri, timeout_s)
    if offset is None:
        return [Finding("warn", "clock", "could not compare clocks with the master: %s" % err)]
    text = "this machine's clock is %+.3f s from the master machine's (+-%.3f s)" % (-offset, err)
    if abs(offset) - err >= CLOCK_FAIL_S:
        return [Finding("fail", "clock", text + ": image stamps look %.1f s %s, which breaks the "
                        "staleness checks (1 s)" % (abs(offset), "old" if offset < 0 else "new"),
                        "sync the clocks: run chrony (or systemd-timesyncd) on every machine, "
                        "pointing the laptops at the robot: `chronyc makestep` once")]
    if abs(offset) - err >= CLOCK_WARN_S:
        return [Finding("warn", "clock", text + ": a noticeable share of the 1 s staleness limit",
                        "sync the clocks (chrony / systemd-timesyncd on every machine)")]
    return [Finding("ok", "clock", text)]


# --- topics ----------------------------------------------------------------------------------------
def _pack_header(fields):
    body = b"".join(struct.pack("<I", len(k) + 1 + len(v)) + k.encode() + b"=" + v.encode()
                    for k, v in fields.items())
    return struct.pack("<I", len(body)) + body


def _recv_exact(sock, n):
    buf = b""
    while len(buf) < n:
        chunk = sock.recv(n - len(buf))
        if not chunk:
            raise ConnectionError("the publisher closed the connection")
        buf += chunk
    return buf


def _parse_header(blob):
    fields, i = {}, 0
    while i + 4 <= len(blob):
        (n,) = struct.unpack_from("<I", blob, i)
        key, _, value = blob[i + 4:i + 4 + n].decode("utf-8", "replace").partition("=")
        fields[key] = value
        i += 4 + n
    return fields


def _has_header(definition):
    for line in (definition or "").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            return line.split()[0] in ("Header", "std_msgs/Header")
    return False


def read_one_message(host, port, topic, timeout_s, clock=time.time):
    """TCPROS-subscribes to topic at host:port and waits for one message.

    Returns dict(type, bytes, header_stamp_s or None, received_s, latching)."""
    with socket.create_connection((host, port), timeout=timeout_s) as sock:
        sock.sendall(_pack_header({"callerid": CALLER_ID, "topic": topic, "md5sum": "*",
                                   "type": "*", "tcp_nodelay": "1"}))
        (n,) = struct.unpack("<I", _recv_exact(sock, 4))
        reply = _parse_header(_recv_exact(sock, n))
        if "error" in reply:
            raise ConnectionError("publisher refused: %s" % reply["error"])
        (n,) = struct.unpack("<I", _recv_exact(sock, 4))
        received = clock()
        payload = _recv_exact(sock, n)
    stamp = None
    if _has_header(reply.get("message_definition")) and len(payload) >= 12:
        _, secs, nsecs = struct.unpack_from("<III", payload, 0)
        stamp = secs + nsecs * 1e-9 if secs else None
    return {"type": reply.get("type", "?"), "bytes": n, "header_stamp_s": stamp,
            "received_s": received, "latching": reply.get("latching") == "1"}


def check_publisher(topic, node, node_uri, timeout_s, idle_level="warn"):
    """One publisher of one topic: reachable as advertised, and a message arrives.

    idle_level: the level of "reachable but silent" (warn for a topic asked for by name)."""
    fix_trap = ("on the machine running %s: export ROS_IP=<its address reachable from here>, "
                "then restart the node" % node)
    try:
        host, port = parse_uri(node_uri)
    except ValueError as exc:
        return Finding("fail", "topic", "%s: publisher %s has a bad URI: %s" % (topic, node, exc))
    if not resolve(host):
        return Finding("fail", "topic", "%s is listed, but no data can arrive: publisher %s "
                       "advertises the name %r, which does not resolve here (the ROS_IP trap)"
                       % (topic, node, host), fix_trap)
    why = tcp_probe(host, port, timeout_s)
    if why:
        return Finding("fail", "topic", "%s is listed, but no data can arrive: publisher %s "
                       "advertises %s:%d, unreachable from here: %s (the ROS_IP trap)"
                       % (topic, node, host, port, why), fix_trap)
    try:
        proxy = xmlrpc.client.ServerProxy(node_uri, transport=TimedTransport(timeout_s))
        code, msg, proto = proxy.requestTopic(CALLER_ID, topic, [["TCPROS"]])
    except (OSError, xmlrpc.client.Error, http.client.HTTPException) as exc:
        return Finding("fail", "topic", "%s: publisher %s does not answer requestTopic: %s"
                       % (topic, node, exc), fix_trap)
    if code != 1 or not proto or proto[0] != "TCPROS":
        return Finding("warn", "topic", "%s: publisher %s offers no TCPROS connection: %s"
                       % (topic, node, msg))
    _, data_host, data_port = proto
    if not resolve(data_host) or tcp_probe(data_host, data_port, timeout_s):
        return Finding("fail", "topic", "%s is listed, but no data can arrive: publisher %s "
                       "sends data from %s:%d, unreachable from here (the ROS_IP trap)"
                       % (topic, node, data_host, data_port), fix_trap)
    try:
        got = read_one_message(data_host, data_port, topic, timeout_s)
    except socket.timeout:
        return Finding(idle_level, "topic", "%s: publisher %s is reachable but sent nothing in "
                       "%.1f s (idle, or it publishes only on events)" % (topic, node, timeout_s),
                       "check that %s is running and fed" % node if idle_level != "ok" else "")
    except (OSError, ConnectionError, struct.error) as exc:
        return Finding("fail", "topic", "%s: the data connection to %s failed: %s"
                       % (topic, node, exc), fix_trap)
    text = "%s: data arrives from %s (%s, %d bytes)" % (topic, node, got["type"], got["bytes"])
    if got["header_stamp_s"] is not None and not got["latching"]:
        age = got["received_s"] - got["header_stamp_s"]
        text += ", stamp age %+.3f s" % age
        if abs(age) >= CLOCK_FAIL_S:
            why = ("in the future: the publisher's clock is %.1f s ahead" % -age if age < 0 else
                   "old: the publisher's clock is %.1f s behind, or it stamps old data" % age)
            return Finding("fail", "clock", text + ", stamps " + why,
                           "sync the clocks of this machine and %s's (chrony / "
                           "systemd-timesyncd on every machine)" % node)
    return Finding("ok", "topic", text)


def resolve_topic(name, namespace=""):
    """A topic name as the master lists it: relative names go under namespace (ROS_NAMESPACE)."""
    if name.startswith("/"):
        return name
    parts = [p for p in (namespace or "").strip("/").split("/") + name.strip("/").split("/") if p]
    return "/" + "/".join(parts)


def check_topics(uri, state, topics=None, timeout_s=DEFAULT_TIMEOUT_S, namespace=""):
    """Findings for the given topics (relative names under `namespace`, like ROS_NAMESPACE;
    default: every published topic, at most MAX_TOPICS), every publisher checked in parallel."""
    pubs = dict((t, nodes) for t, nodes in state[0])
    if topics:
        wanted = [resolve_topic(t, namespace) for t in topics]
    else:
        wanted = sorted(pubs)[:MAX_TOPICS]
    proxy, _ = master_proxy(uri, timeout_s)
    findings, jobs = [], []
    node_uris = {}
    for topic in wanted:
        if topic not in pubs:
            findings.append(Finding("fail", "topic", "%s has no publisher" % topic,
                                    "start the node that publishes it (rostopic list shows what "
                                    "exists; check the namespace)"))
            continue
        for node in pubs[topic]:
            if node not in node_uris:
                try:
                    code, _, node_uri = proxy.lookupNode(CALLER_ID, node)
                except (OSError, xmlrpc.client.Error, http.client.HTTPException):
                    code, node_uri = 0, ""
                node_uris[node] = node_uri if code == 1 else ""
            jobs.append((topic, node, node_uris[node]))
    results = [None] * len(jobs)

    idle_level = "warn" if topics else "ok"

    def run(i, job):
        results[i] = check_publisher(job[0], job[1], job[2], timeout_s, idle_level)

    threads = [threading.Thread(target=run, args=(i, j), daemon=True) for i, j in enumerate(jobs)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(4 * timeout_s + 1.0)
    for job, result in zip(jobs, results):
        findings.append(result or Finding("warn", "topic", "%s: check of %s did not finish"
                                          % (job[0], job[1])))
    return findings


# --- the whole report --------------------------------------------------------------------------------
def run_checks(env=None, topics=None, timeout_s=DEFAULT_TIMEOUT_S, clock_check=True):
    env = dict(os.environ if env is None else env)
    findings = check_env(env)
    uri = env.get("ROS_MASTER_URI", "")
    master, state = check_master(uri, timeout_s) if uri else ([], None)
    findings += master
    if state is not None:
        if clock_check:
            findings += check_clock(uri, timeout_s)
        findings += check_topics(uri, state, topics, timeout_s, env.get("ROS_NAMESPACE", ""))
    return findings


def main(argv=None):
    parser = argparse.ArgumentParser(prog="net_check", description=__doc__.split("\n")[0])
    parser.add_argument("--topic", action="append", default=[],
                        help="check this topic only (repeatable; a relative name goes under "
                             "$ROS_NAMESPACE; default: every published topic)")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S,
                        help="seconds per connection / per first message (default %(default)s)")
    parser.add_argument("--no-clock", action="store_true", help="skip the clock comparison")
    parser.add_argument("--json", action="store_true", help="print the findings as JSON")
    args = parser.parse_args(argv)
    findings = run_checks(topics=args.topic, timeout_s=args.timeout,
                          clock_check=not args.no_clock)
    if args.json:
        print(json.dumps([f.as_dict() for f in findings], indent=2))
    else:
        for f in findings:
            print(f.line())
        fails = sum(1 for f in findings if f.level == "fail")
        warns = sum(1 for f in findings if f.level == "warn")
        print("net_check: %d fault(s), %d warning(s)" % (fails, warns))
    return 1 if any(f.level == "fail" for f in findings) else 0
