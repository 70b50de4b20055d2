"""ROS names for many robots: namespace checks and tf frame prefixes (no ROS import).

At the root namespace every frame keeps its plain name ("base_link", "odom", "laser"); under a
namespace it gets that namespace as a prefix ("/r1/" -> "r1/base_link"), so the tf trees of several
robots on one master never mix. A node's `~tf_prefix` parameter overrides the derived prefix.
"""
import re

# One ROS graph-resource name part: a letter first, then letters, digits and underscores.
_NAME_PART = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def namespace_problem(name):
    """Why `name` cannot be a robot namespace, or None when it can.

    A robot namespace is one or more ROS name parts joined by "/" ("r1", "class_a/r1"), each
    part starting with a letter and holding only letters, digits and underscores. A leading or
    trailing "/" is accepted and ignored; the empty name means the root namespace.
    """
    if not isinstance(name, str):
        return "a robot name must be text, got %r" % (name,)
    stripped = name.strip("/")
    if stripped == "":
        return None
    for part in stripped.split("/"):
        if part == "":
            return "robot name %r has an empty part ('//')" % name
        if not _NAME_PART.match(part):
            return ("robot name %r: %r must start with a letter and hold only letters, digits "
                    "and '_'" % (name, part))
    return None


def tf_prefix_from_namespace(namespace):
    """The frame prefix of a node in `namespace` ("/r1/" -> "r1", "/" -> "")."""
    return (namespace or "").strip("/")


def prefixed_frame(prefix, frame):
    """`frame` under `prefix`: ("r1", "base_link") -> "r1/base_link"; ("", "odom") -> "odom".

    A frame that already starts with the prefix, or an empty frame, is returned unchanged.
    """
    prefix = (prefix or "").strip("/")
    frame = (frame or "").lstrip("/")
    if not prefix or not frame or frame.startswith(prefix + "/"):
        return frame
    return prefix + "/" + frame
