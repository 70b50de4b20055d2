"""Reading node parameters with a type check and a clear message instead of a crash."""
import math

import rospy


def get_param(name, default, kind=None, minimum=None, maximum=None):
    """rospy.get_param with validation.

    A missing parameter gives `default`. A value of the wrong type, NaN/inf, or outside
    [minimum, maximum] logs one warning naming the parameter and gives `default` too, so a typo
    in a YAML file never leaves a node with None or a string where it needs a number.
    """
    kind = kind or type(default)
    value = rospy.get_param(name, default)
    try:
        if kind is bool:
            if isinstance(value, str):
                value = {"true": True, "false": False}[value.strip().lower()]
            value = bool(value)
        elif kind in (int, float):
            if isinstance(value, bool):
                raise TypeError("boolean")
            value = kind(value)
            if not math.isfinite(value):
                raise ValueError("not finite")
        else:
            value = kind(value)
    except (TypeError, ValueError, KeyError):
        rospy.logwarn("parameter %s=%r is not a valid %s; using %r", rospy.resolve_name(name),
                      value, kind.__name__, default)
        return default
    if (minimum is not None and value < minimum) or (maximum is not None and value > maximum):
        rospy.logwarn("parameter %s=%r is outside [%s, %s]; using %r", rospy.resolve_name(name),
                      value, minimum, maximum, default)
        return default
    return value
