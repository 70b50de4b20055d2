"""A classroom of simulated robots on one master: the robot list -> one roslaunch file (no ROS).

The list (config/classroom.yaml) names each robot, its scenario and its world:

    web_port: 8080            # the ONE web_video_server, at the root, serves every robot
    web_address: 0.0.0.0
    robots:
      - {name: r1, scenario: ftl, world: room_person_walk}
      - {name: r2, scenario: line_follow, world: line_track_red, args: {line_color: red}}

Each robot becomes one <include> of its scenario's launch file with ns:=<name>, sim:=true,
with_controller:=true, web_video:=false and its own world, so its nodes live under /<name>/ and
its sim_bot obeys only /<name>/cmd_vel. A robot that cannot be started (odd name, name used twice,
unknown scenario or world, bad args) is left out with one message saying why; the others start.
"""
import re
import xml.etree.ElementTree as ElementTree
from xml.sax.saxutils import quoteattr

from morbot_common.names import namespace_problem

# scenario name (as written in the list, case-insensitive) -> launch file of package workshop
SCENARIOS = {
    "ftl": "FTL_demo.launch",
    "line_follow": "line_follow.launch",
    "line_follow_with_detection": "line_follow_with_detection.launch",
    "lmite": "LMITE_demo.launch",
    "tfinl": "TFINL_demo.launch",
}
# args the launcher sets itself; a robot's `args` may override sim / with_controller / world only
FIXED_ARGS = ("ns", "web_video")
_ARG_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
DEFAULT_WEB_PORT = 8080
DEFAULT_WEB_ADDRESS = "0.0.0.0"


class ClassroomError(ValueError):
    """The list as a whole is unusable (not a mapping, no robot left, bad web port)."""


def _arg_text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def check_robot(entry, taken, world_exists, launch_args=None):
    """(robot dict, None) for a usable entry of the list, or (None, why) when it is left out.

    entry: one item of `robots`; taken: names already accepted; world_exists(name) -> bool;
    launch_args(launch file name) -> the args that file declares with a default (None: unchecked).
    The robot dict holds name (no slashes), launch (file name) and args (ordered (name, text)).
    """
    if not isinstance(entry, dict):
        return None, "robot entry %r is not a mapping with name, scenario and world" % (entry,)
    name = entry.get("name")
    problem = namespace_problem(name) if name not in (None, "") else "a robot needs a name"
    if problem:
        return None, problem
    name = name.strip("/")
    if name in taken:
        return None, "robot name %r is used twice" % name
    scenario = str(entry.get("scenario", "")).strip().lower()
    if scenario not in SCENARIOS:
        return None, "robot %r: unknown scenario %r (one of: %s)" % (
            name, entry.get("scenario"), ", ".join(sorted(SCENARIOS)))
    world = entry.get("world")
    if not isinstance(world, str) or not world or not world_exists(world):
        return None, "robot %r: unknown world %r" % (name, world)
    extra = entry.get("args") or {}
    if not isinstance(extra, dict):
        return None, "robot %r: args must be a mapping of launch args, got %r" % (name, extra)
    args = [("ns", name), ("sim", "true"), ("with_controller", "true"), ("world", world),
            ("web_video", "false")]
    for key in sorted(extra):
        if not isinstance(key, str) or not _ARG_NAME.match(key) or key in FIXED_ARGS:
            return None, "robot %r: launch arg %r cannot be set here" % (name, key)
        if launch_args is not None and key not in launch_args(SCENARIOS[scenario]):
            return None, "robot %r: %s has no arg %r" % (name, SCENARIOS[scenario], key)
        value = extra[key]
        if isinstance(value, (dict, list, tuple)) or value is None:
            return None, "robot %r: launch arg %s=%r is not a single value" % (name, key, value)
        args = [(k, v) for k, v in args if k != key] + [(key, _arg_text(value))]
    return {"name": name, "scenario": scenario, "launch": SCENARIOS[scenario], "args": args}, None


def plan(config, world_exists, launch_args=None):
    """(robots, web (port, address), messages) from the parsed list; raises ClassroomError."""
    if not isinstance(config, dict):
        raise ClassroomError("the classroom list must be a mapping with a `robots` list")
    entries = config.get("robots")
    if not isinstance(entries, list) or not entries:
        raise ClassroomError("the classroom list has no `robots` list")
    port = config.get("web_port", DEFAULT_WEB_PORT)
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise ClassroomError("web_port %r is not a port number (0: any free port)" % (port,))
    address = str(config.get("web_address", DEFAULT_WEB_ADDRESS))
    robots, messages, taken = [], [], set()
    for entry in entries:
        robot, why = check_robot(entry, taken, world_exists, launch_args)
        if robot is None:
            messages.append("classroom: left out: " + why)
            continue
        taken.add(robot["name"])
        robots.append(robot)
    if not robots:
        raise ClassroomError("no robot of the list can be started")
    return robots, (port, address), messages


def declared_args(launch_path):
    """Names of the args a launch file declares with a default (the ones a caller may set)."""
    root = ElementTree.parse(launch_path).getroot()
    return {a.get("name") for a in root.iter("arg") if a.get("default") is not None}


def launch_xml(robots, web, web_video=True):
    """The roslaunch XML text: one include per robot, one web_video_server at the root."""
    lines = ["<launch>",
             "  <!-- Generated by classroom_sim.py: %d simulated robot(s) on one master. -->"
             % len(robots)]
    for robot in robots:
        lines.append("  <include file=\"$(find workshop)/launch/%s\">" % robot["launch"])
        for key, value in robot["args"]:
            lines.append("    <arg name=%s value=%s/>" % (quoteattr(key), quoteattr(value)))
        lines.append("  </include>")
    if web_video:
        lines += ["  <include file=\"$(find web_video_server)/launch/web_video_server.launch\">",
                  "    <arg name=\"port\" value=%s/>" % quoteattr(str(web[0])),
                  "    <arg name=\"address\" value=%s/>" % quoteattr(web[1]),
                  "  </include>"]
    lines.append("</launch>")
    return "\n".join(lines) + "\n"
