"""The live tuning page, /tune, served by web_video_server (plain HTML and a little JS).

For each running node with a dynamic_reconfigure server: a slider and a number field per
parameter (range and unit from the node's declaration), Save and Reset buttons (the node's
~save_params / ~reset_params), and a live image stream beside them. The page talks to a small
JSON API under the same prefix:

    GET  /tune                 the page
    GET  /tune/api/nodes       {"nodes": [{"node", "params": [{name, type, min, max, value, unit, ...}]}],
                                "image_topics": [...]}
    POST /tune/api/set         {"node": "/AI_driver", "name": "angular_gain", "value": 0.001}
    POST /tune/api/save        {"node": "/AI_driver"}        (and /tune/api/reset)

Bad input (unknown node or parameter, not a number, NaN, out of range) -> HTTP 400 with
{"error": "..."} and a log line; nothing is sent to the node. `TunePage` is ROS-free; `RosBackend`
is what the running server uses (dynamic_reconfigure clients and std_srvs/Trigger calls); importing
this module registers /tune (web_video_server does so at start-up).
"""
import json

from morbot_common.param_decl import BadValue, ParamDeclaration
from web_video_server import routes

PREFIX = "/tune"
MAX_BODY_BYTES = 4096


class TuneError(Exception):
    """A request that cannot be carried out; the text goes to the page and the log."""




class TunePage:
    """backend: nodes() -> [node name], params(node) -> [param dict with value], set(node, name,
    value) -> new value, trigger(node, "save_params"|"reset_params") -> (ok, message),
    image_topics() -> [topic]. log(level, text)."""

    def __init__(self, backend, log):
        self.backend = backend
        self.log = log

    def handle(self, request):
        path = request.path.rstrip("/")
        try:
            if request.method == "GET" and path == PREFIX:
                return routes.Response(200, "text/html; charset=utf-8", PAGE)
            if request.method == "GET" and path == PREFIX + "/api/nodes":
                return self._json(200, self.nodes())
            if request.method == "POST" and path in (PREFIX + "/api/set", PREFIX + "/api/save",
                                                     PREFIX + "/api/reset"):
                body = self._body(request)
                node = self._node(body)
                if path.endswith("/set"):
                    return self._json(200, self.set(node, body))
                ok, message = self.backend.trigger(node, "save_params" if path.endswith("/save")
                                                   else "reset_params")
                if not ok:
                    raise TuneError("%s: %s" % (node, message))
                return self._json(200, {"node": node, "message": message})
        except TuneError as exc:
            self.log("warn", "tune: refused: %s" % exc)
            return self._json(400, {"error": str(exc)})
        return self._json(404, {"error": "not found: %s %s" % (request.method, request.path)})

    @staticmethod
    def _json(status, data):
        return routes.Response(status, "application/json", json.dumps(data))

    @staticmethod
    def _body(request):
        if len(request.body) > MAX_BODY_BYTES:
            raise TuneError("request body over %d bytes" % MAX_BODY_BYTES)
        try:
            body = json.loads(request.body.decode("utf-8"))
        except (ValueError, UnicodeDecodeError):
            raise TuneError("the request body is not JSON")
        if not isinstance(body, dict):
            raise TuneError("the request body must be a JSON object")
        return body

    def _node(self, body):
        node = body.get("node")
        known = self.backend.nodes()
        if not isinstance(node, str) or node not in known:
            raise TuneError("unknown node %r (nodes with a tuning server: %s)" % (node, ", ".join(known) or "none"))
        return node

    def nodes(self):
        out = []
        for node in self.backend.nodes():
            try:
                params = self.backend.params(node)
            except TuneError as exc:
                self.log("warn", "tune: %s" % exc)
                continue
            decl = ParamDeclaration(params)
            for p in params:
                p["unit"] = decl.unit(p["name"])
            out.append({"node": node, "params": params})
        return {"nodes": out, "image_topics": self.backend.image_topics()}

    def set(self, node, body):
        name = body.get("name")
        decl = ParamDeclaration(self.backend.params(node))
        if name not in decl.by_name:
            raise TuneError("%s has no parameter %r (it has: %s)" % (node, name, ", ".join(decl.names)))
        try:
            value = decl.in_range(name, body.get("value"))
        except BadValue as exc:
            raise TuneError("%s: %s" % (node, exc))
        new = self.backend.set(node, name, value)
        self.log("info", "tune: %s %s = %r" % (node, name, new))
        return {"node": node, "name": name, "value": new}


class RosBackend:
    """dynamic_reconfigure clients (cached per node) and Trigger calls, from a rospy node."""

    def __init__(self, timeout_s=3.0):
        import rosgraph
        self._master = rosgraph.Master("/web_video_server/tune")
        self._clients = {}
        self.timeout_s = timeout_s

    def nodes(self):
        _, _, services = self._master.getSystemState()
        names = set(s for s, _ in services)
        return sorted(s[:-len("/set_parameters")] for s in names
                      if s.endswith("/set_parameters") and s[:-len("/set_parameters")] + "/save_params" in names)

    def _client(self, node):
        from dynamic_reconfigure.client import Client
        client = self._clients.get(node)
        if client is None:
            try:
                client = Client(node, timeout=self.timeout_s)
            except Exception as exc:  # the node went away between listing and asking
                raise TuneError("%s does not answer: %s" % (node, exc))
            self._clients[node] = client
        return client

    def params(self, node):
        client = self._client(node)
        config = client.get_configuration(timeout=self.timeout_s)
        descriptions = client.get_parameter_descriptions(timeout=self.timeout_s)
        if config is None or descriptions is None:
            self._clients.pop(node, None)
            raise TuneError("%s does not answer" % node)
        out = []
        for d in descriptions:
            out.append({"name": d["name"], "type": d["type"], "min": d.get("min"), "max": d.get("max"),
                        "default": d.get("default"), "description": d.get("description", ""),
                        "value": config.get(d["name"])})
        return out

    def set(self, node, name, value):
        try:
            config = self._client(node).update_configuration({name: value})
        except Exception as exc:
            self._clients.pop(node, None)
            raise TuneError("%s did not take %s: %s" % (node, name, exc))
        return config[name]

    def trigger(self, node, service):
        import rospy
        from std_srvs.srv import Trigger
        try:
            answer = rospy.ServiceProxy(node + "/" + service, Trigger)()
        except Exception as exc:
            return False, "%s/%s failed: %s" % (node, service, exc)
        return answer.success, answer.message

    @staticmethod
    def image_topics():
        import rospy
        try:
            return sorted(n for n, t in rospy.get_published_topics() if t == "sensor_msgs/Image")
        except Exception:
            return []


def install(backend, log):
    """Registers /tune with the streaming server (POSTs change the robot: access token off loopback)."""
    page = TunePage(backend, log)
    routes.register(PREFIX, page.handle, changes_state=True)
    return page


PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>Tune it live</title>
<style>
body{font-family:sans-serif;margin:0;background:#222;color:#eee;display:flex;flex-wrap:wrap}
#controls{flex:1 1 460px;padding:8px;max-width:640px}#video{flex:1 1 320px;padding:8px}
fieldset{border:1px solid #555;margin:0 0 10px 0}legend{font-weight:bold;color:#9cf}
.row{display:grid;grid-template-columns:13em 1fr 6em;gap:6px;align-items:center;margin:2px 0}
.row small{color:#aaa}input[type=number]{width:6em}img{max-width:100%;background:#000}
#status{min-height:1.4em;padding:4px;color:#9f9}#status.error{color:#f88}
button{margin:4px 6px 0 0}
</style></head>
<body>
<div id="controls"><h1 style="font-size:1.1em">Tune it live</h1><div id="status"></div><div id="nodes">loading...</div></div>
<div id="video"><select id="topic"></select><img id="stream" alt="live stream"></div>
<script>
"use strict";
function el(tag, text){var e=document.createElement(tag); if(text!==undefined){e.textContent=text;} return e;}
function status(text, bad){var s=document.getElementById("status"); s.textContent=text; s.className=bad?"error":"";}
function post(what, body){
  return fetch("/tune/api/"+what, {method:"POST", headers:{"Content-Type":"application/json"}, body:JSON.stringify(body)})
    .then(function(r){return r.json().then(function(j){if(!r.ok){throw new Error(j.error||r.statusText);} return j;});});
}
function row(node, p){
  var div=el("div"); div.className="row";
  var label=el("label", p.name+" "); var unit=el("small", p.unit?"["+p.unit+"]":""); label.appendChild(unit);
  label.title=p.description; div.appendChild(label);
  var slider=el("input"), field=el("input");
  if(p.type==="bool"){slider.type="checkbox"; slider.checked=!!p.value; field.type="hidden";}
  else{
    slider.type="range"; slider.min=p.min; slider.max=p.max;
    slider.step=(p.type==="int")?1:(p.max-p.min)/1000; slider.value=p.value;
    field.type="number"; field.min=p.min; field.max=p.max; field.step="any"; field.value=p.value;
  }
  slider.dataset.node=node; slider.dataset.name=p.name; field.dataset.node=node; field.dataset.name=p.name;
  function send(value){
    post("set", {node:node, name:p.name, value:value}).then(function(j){
      if(p.type==="bool"){slider.checked=j.value;} else {slider.value=j.value; field.value=j.value;}
      status(node+": "+p.name+" = "+j.value, false);
    }).catch(function(e){status(e.message, true); field.value=slider.value;});
  }
  slider.addEventListener("change", function(){send(p.type==="bool"?slider.checked:Number(slider.value));});
  field.addEventListener("change", function(){send(field.value);});
  div.appendChild(slider); div.appendChild(field);
  return div;
}
function load(){
  fetch("/tune/api/nodes").then(function(r){return r.json();}).then(function(data){
    var box=document.getElementById("nodes"); box.textContent="";
    if(!data.nodes.length){box.textContent="No node with a tuning server is running.";}
    data.nodes.forEach(function(n){
      var fs=el("fieldset"); fs.appendChild(el("legend", n.node));
      n.params.forEach(function(p){fs.appendChild(row(n.node, p));});
      ["save","reset"].forEach(function(what){
        var b=el("button", what==="save"?"Save":"Reset"); b.dataset.node=n.node; b.dataset.action=what;
        b.addEventListener("click", function(){
          post(what, {node:n.node}).then(function(j){status(j.message, false); if(what==="reset"){load();}})
            .catch(function(e){status(e.message, true);});
        });
        fs.appendChild(b);
      });
      box.appendChild(fs);
    });
    var sel=document.getElementById("topic"); sel.textContent="";
    data.image_topics.forEach(function(t){var o=el("option", t); o.value=t; sel.appendChild(o);});
    var pick=data.image_topics.filter(function(t){return t.indexOf("overlay")>=0;})[0]||data.image_topics[0];
    if(pick){sel.value=pick; show(pick);}
  }).catch(function(e){status("cannot list the nodes: "+e.message, true);});
}
function show(topic){document.getElementById("stream").src="/stream?topic="+encodeURIComponent(topic);}
document.getElementById("topic").addEventListener("change", function(e){show(e.target.value);});
load();
</script>
</body></html>
"""


def _ros_log(level, text):
    import rospy
    {"error": rospy.logerr, "warn": rospy.logwarn, "info": rospy.loginfo}.get(level, rospy.logdebug)(text)


# web_video_server imports this module at start-up (after rospy.init_node): that serves /tune.
install(RosBackend(), _ros_log)
