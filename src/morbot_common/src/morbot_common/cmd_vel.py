"""Velocity commands as the driving nodes publish them (geometry_msgs/Twist on cmd_vel).

Only linear.x (m/s, forward) and angular.z (rad/s, counter-clockwise) are set, like the workshop
scripts do. A NaN or infinite component is sent as 0.0: a broken computation stops the robot
instead of handing the motor driver garbage.
"""
import math

import rospy
from geometry_msgs.msg import Twist


def make_twist(linear_x, angular_z):
    """Twist with linear.x = linear_x (m/s) and angular.z = angular_z (rad/s); non-finite -> 0."""
    msg = Twist()
    msg.linear.x = float(linear_x) if math.isfinite(linear_x) else 0.0
    msg.angular.z = float(angular_z) if math.isfinite(angular_z) else 0.0
    return msg


class CmdVelPublisher:
    """A Twist publisher on `topic` with publish(linear_x, angular_z) and a shutdown stop."""

    def __init__(self, topic, queue_size=1):
        self._pub = rospy.Publisher(topic, Twist, queue_size=queue_size)

    @property
    def resolved_name(self):
        return self._pub.resolved_name

    def publish(self, linear_x, angular_z):
        self._pub.publish(make_twist(linear_x, angular_z))

    def stop_at_shutdown(self):
        """Zero Twist; at shutdown the publisher may already be closed, which is not an error."""
        try:
            self.publish(0.0, 0.0)
        except rospy.ROSException:
            pass
