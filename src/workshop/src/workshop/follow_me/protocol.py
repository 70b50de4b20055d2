"""The JSON commands on the MQTT topic `robot/control` (SPEC 7.1).

    {"command": "activate"} | "deactivate" | "stop" | "emergency_stop"
    {"command": "left" | "right" | "forward" | "backward", "angle": <int degrees>}

decode() never raises: bad payloads come back as a ProtocolError value with a reason that is fit
for a log line, so a node can log it and carry on. Before json.loads it refuses payloads larger
than MAX_PAYLOAD_BYTES and JSON nested deeper than MAX_DEPTH (a command is one flat object):
Python's JSON parser recurses once per level, so ~2 KB of `[[[[...` would otherwise raise
RecursionError on the MQTT client's thread. Extra keys are allowed (the vision node adds
"source" so that it can recognise its own messages), so the original workshop scripts, which read
only "command" and "angle", keep working.
"""
import json
import math

DEFAULT_TOPIC = "robot/control"
# The emergency-stop path: every message on this topic is an emergency stop, whatever its
# payload. The nodes read it on a connection of its own, so a flood on robot/control (which
# fills that connection's queue at the broker) cannot delay or drop it.
ESTOP_TOPIC = "robot/estop"

ACTIVATE = "activate"
DEACTIVATE = "deactivate"
STOP = "stop"
EMERGENCY_STOP = "emergency_stop"
LEFT = "left"
RIGHT = "right"
FORWARD = "forward"
BACKWARD = "backward"

PLAIN_COMMANDS = (ACTIVATE, DEACTIVATE, STOP, EMERGENCY_STOP)
MOTION_COMMANDS = (LEFT, RIGHT, FORWARD, BACKWARD)
ALL_COMMANDS = PLAIN_COMMANDS + MOTION_COMMANDS

# Largest angle the vision side can produce is atan(320 / 0.01) -> 90 degrees.
MAX_ANGLE_DEG = 90

# A real command is ~60 bytes and one level deep; these leave room for extra keys.
MAX_PAYLOAD_BYTES = 4096
MAX_DEPTH = 8


class Command(object):
    """A valid command. angle_deg is an int in 0..90 for motion commands, None otherwise."""

    __slots__ = ("name", "angle_deg", "source")

    def __init__(self, name, angle_deg=None, source=None):
        self.name = name
        self.angle_deg = angle_deg
        self.source = source

    def __eq__(self, other):
        return (isinstance(other, Command) and self.name == other.name
                and self.angle_deg == other.angle_deg)

    def __repr__(self):
        if self.angle_deg is None:
            return "Command(%s)" % self.name
        return "Command(%s, %d deg)" % (self.name, self.angle_deg)


class ProtocolError(object):
    """A payload that is not a valid command; reason says why (for the log)."""

    __slots__ = ("reason",)

    def __init__(self, reason):
        self.reason = reason

    def __repr__(self):
        return "ProtocolError(%s)" % self.reason


def encode(name, angle_deg=None, source=None):
    """Command -> JSON bytes. Motion commands need an angle (rounded to int degrees)."""
    if name not in ALL_COMMANDS:
        raise ValueError("unknown command %r" % (name,))
    payload = {"command": name}
    if name in MOTION_COMMANDS:
        if angle_deg is None or not math.isfinite(float(angle_deg)):
            raise ValueError("command %r needs a finite angle" % name)
        payload["angle"] = int(round(min(max(float(angle_deg), 0.0), MAX_ANGLE_DEG)))
    if source:
        payload["source"] = str(source)
    return json.dumps(payload, separators=(",", ":")).encode("utf-8")


def _shorten(raw, limit=80):
    text = repr(raw)
    return text if len(text) <= limit else text[:limit] + "..."


def nesting_depth(text, limit):
    """Deepest [ / { nesting in JSON text (brackets inside strings do not count), counting no
    further than limit + 1: a linear scan without recursion, safe on any input."""
    depth = deepest = 0
    in_string = escaped = False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > deepest:
                deepest = depth
                if deepest > limit:
                    break
        elif ch in "]}":
            depth -= 1
    return deepest


def decode(payload, max_bytes=MAX_PAYLOAD_BYTES, max_depth=MAX_DEPTH):
    """JSON bytes/str -> Command, or ProtocolError(reason) for anything invalid (too large:
    reason starts with "too large", too deeply nested: "too deep")."""
    size = len(payload)
    if size > max_bytes:
        return ProtocolError("too large: %d bytes (limit %d)" % (size, max_bytes))
    try:
        text = payload.decode("utf-8") if isinstance(payload, (bytes, bytearray)) else str(payload)
    except UnicodeDecodeError:
        return ProtocolError("payload is not UTF-8: %s" % _shorten(payload))
    depth = nesting_depth(text, max_depth)
    if depth > max_depth:
        return ProtocolError("too deep: JSON nested more than %d levels: %s" % (max_depth, _shorten(text, 40)))
    try:
        data = json.loads(text)
    except (ValueError, RecursionError):
        return ProtocolError("malformed JSON: %s" % _shorten(text))
    if not isinstance(data, dict):
        return ProtocolError("JSON is not an object: %s" % _shorten(text))
    name = data.get("command")
    if not isinstance(name, str):
        return ProtocolError("no \"command\" string in %s" % _shorten(text))
    name = name.strip().lower()
    if name not in ALL_COMMANDS:
        return ProtocolError("unknown command %r" % name)
    source = data.get("source")
    source = source if isinstance(source, str) else None
    if name in PLAIN_COMMANDS:
        return Command(name, None, source)
    angle = data.get("angle")
    if angle is None:
        return ProtocolError("command %r without \"angle\"" % name)
    if isinstance(angle, bool) or not isinstance(angle, (int, float)):
        # Strings such as "12" are refused: the protocol says int degrees.
        return ProtocolError("command %r has a non-numeric angle %s" % (name, _shorten(angle)))
    if not math.isfinite(angle) or angle < -MAX_ANGLE_DEG or angle > MAX_ANGLE_DEG:
        return ProtocolError("command %r has an angle out of range: %r" % (name, angle))
    # The direction is in the command name; the angle is a magnitude.
    return Command(name, int(round(abs(angle))), source)
