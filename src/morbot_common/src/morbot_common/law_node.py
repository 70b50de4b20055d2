"""The rospy side shared by the driving nodes (AI_driver, seg_drive, face_control, the line nodes).

    class AIDriverNode(LawNode):
        def __init__(self):
            LawNode.__init__(self, "AI_driver", AIDriverConfig)   # tunables, cmd_vel, shutdown stop
            self.subscribe_image_size()
        def apply_params(self, values): ...                      # start and every change
        def watchdog(self, now_s): ...                           # every ~watchdog_period_s

What it holds, once: the cmd_vel publisher (zero Twist at shutdown), the latest /image_size,
a watchdog timer whose period is the `watchdog_period_s` tunable (re-armed when it changes),
the live-tunable parameters (morbot_common.tunable) and one log line per change of StopReason
(INFO for driving and start-up, WARN for a stop).
"""
import threading

import rospy
from std_msgs.msg import Int32MultiArray

from morbot_common.cmd_vel import CmdVelPublisher
from morbot_common.ros_params import get_param
from morbot_common.tunable import TunableParams

LOG_PERIOD_S = 5.0


class LawNode:
    def __init__(self, name, config_type, cmd_vel_default="cmd_vel"):
        self.name = name
        self.lock = threading.RLock()
        self.image_size_px = (0, 0)
        self._reason = None
        self._timer = None
        self._timer_period_s = None
        self.cmd_pub = CmdVelPublisher(get_param("~cmd_vel_topic", cmd_vel_default, str))
        rospy.on_shutdown(self.shutdown)
        self.params = TunableParams(config_type, self._on_params)

    # --- parameters and watchdog ---------------------------------------------------------------
    def _on_params(self, values):
        with self.lock:
            self.apply_params(values)
        period_s = values.get("watchdog_period_s")
        if period_s and period_s != self._timer_period_s:
            if self._timer is not None:
                self._timer.shutdown()
            self._timer_period_s = period_s
            self._timer = rospy.Timer(rospy.Duration(period_s), self._on_timer)

    def apply_params(self, values):
        """Override: take the {name: value} of the declaration (called under self.lock)."""

    def _on_timer(self, _event):
        self.watchdog(rospy.get_time())

    def watchdog(self, now_s):
        """Override: called every watchdog_period_s."""

    # --- image size ------------------------------------------------------------------------------
    def subscribe_image_size(self):
        rospy.Subscriber(get_param("~image_size_topic", "image_size", str), Int32MultiArray,
                         self._on_image_size, queue_size=1, tcp_nodelay=True)

    def _on_image_size(self, msg):
        data = list(msg.data)
        if len(data) >= 2 and data[0] > 0 and data[1] > 0:
            with self.lock:
                self.image_size_px = (int(data[0]), int(data[1]))
                self.image_size_changed(*self.image_size_px)
        else:
            rospy.logwarn_throttle(LOG_PERIOD_S, "%s: ignoring /image_size %s (want [width, height] > 0)"
                                   % (self.name, data))

    def image_size_changed(self, width_px, height_px):
        """Override to use the new size (called under self.lock)."""

    # --- output ----------------------------------------------------------------------------------
    def publish(self, linear_x, angular_z):
        self.cmd_pub.publish(linear_x, angular_z)

    def report(self, reason, detail=""):
        """One log line when the StopReason differs from the last one reported."""
        if reason == self._reason:
            return
        self._reason = reason
        text = "%s: %s%s%s" % (self.name, "" if reason.quiet else "stopping: ", reason.value,
                               " (%s)" % detail if detail else "")
        (rospy.loginfo if reason.quiet else rospy.logwarn)(text)

    def shutdown(self):
        if self._timer is not None:
            self._timer.shutdown()
        self.cmd_pub.stop_at_shutdown()
