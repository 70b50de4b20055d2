"""Velocity commands as the driving nodes publish them (geometry_msgs/Twist on cmd_vel).

Only linear.x (m/s, forward) and angular.z (rad/s, counter-clockwise) are set, like the workshop
scripts do (publish_twist() sends a whole Twist, for the mecanum follower). A NaN or infinite
component is sent as 0.0: a broken computation stops the robot instead of handing the motor
driver garbage.

The publisher also watches for the motor controller: when nobody subscribes to cmd_vel (the
controller died or was never started) it logs one warning and publishes False on the latched
topic `~cmd_vel_connected` (std_msgs/Bool); when a subscriber is back, one info line and True.
"""
import math
import time

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Bool


def make_twist(linear_x, angular_z):
    """Twist with linear.x = linear_x (m/s) and angular.z = angular_z (rad/s); non-finite -> 0."""
    msg = Twist()
    msg.linear.x = float(linear_x) if math.isfinite(linear_x) else 0.0
    msg.angular.z = float(angular_z) if math.isfinite(angular_z) else 0.0
    return msg


def _finite_or_zero(value):
    return float(value) if math.isfinite(value) else 0.0


class SubscriberPresence(object):
    """Change detector for "is anybody listening": update(now_s, count) returns a
    (present: bool, log text or None) pair when the answer changes, else None. A missing subscriber is only
    reported after grace_s from start (the controller may start a little after the law node)."""

    def __init__(self, topic, start_s, grace_s=2.0):
        self.topic = topic
        self.present = None
        self._start_s = start_s
        self.grace_s = grace_s

    def update(self, now_s, count):
        present = count > 0
        if present == self.present:
            return None
        if not present and self.present is None and now_s - self._start_s < self.grace_s:
            return None
        first = self.present is None
        self.present = present
        if present:
            if first:
                return True, None  # the normal start: nothing to say
            return True, "%s: the motor controller subscribes again: commands reach it" % self.topic
        return False, "%s: no subscriber (is the motor controller running?): commands go nowhere" % self.topic


class CmdVelPublisher:
    """A Twist publisher on `topic` with publish(linear_x, angular_z) and a shutdown stop.

    watch_period_s: how often to check for a subscriber (0: never); status_topic: the latched
    Bool saying whether one is there."""

    def __init__(self, topic, queue_size=1, watch_period_s=0.5, status_topic="~cmd_vel_connected"):
        self._pub = rospy.Publisher(topic, Twist, queue_size=queue_size)
        self._presence = None
        self._timer = None
        if watch_period_s > 0:
            self._status_pub = rospy.Publisher(status_topic, Bool, queue_size=1, latch=True)
            self._presence = SubscriberPresence(self._pub.resolved_name, time.monotonic())
            self._timer = rospy.Timer(rospy.Duration(watch_period_s), self._watch)

    @property
    def resolved_name(self):
        return self._pub.resolved_name

    @property
    def controller_present(self):
        """True / False once known, None before the first answer."""
        return None if self._presence is None else self._presence.present

    def _watch(self, _event=None):
        change = self._presence.update(time.monotonic(), self._pub.get_num_connections())
        if change is None:
            return
        present, text = change
        if text:
            (rospy.loginfo if present else rospy.logwarn)(text)
        try:
            self._status_pub.publish(Bool(data=present))
        except rospy.ROSException:
            pass

    def publish(self, linear_x, angular_z):
        self._pub.publish(make_twist(linear_x, angular_z))

    def publish_twist(self, linear_x, linear_y, angular_z):
        """All three velocities of a holonomic base (m/s, m/s, rad/s); non-finite -> 0."""
        msg = Twist()
        msg.linear.x, msg.linear.y = _finite_or_zero(linear_x), _finite_or_zero(linear_y)
        msg.angular.z = _finite_or_zero(angular_z)
        self._pub.publish(msg)

    def stop_at_shutdown(self):
        """Zero Twist; at shutdown the publisher may already be closed, which is not an error."""
        if self._timer is not None:
            self._timer.shutdown()
        try:
            self.publish(0.0, 0.0)
        except rospy.ROSException:
            pass
