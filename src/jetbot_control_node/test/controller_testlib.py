"""Shared by the jetbot_controller rostest nodes: a steady /cmd_vel publisher that remembers when
it last published, waiting helpers, and the controller's pid (to send it SIGTERM)."""
import threading
import time
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log

from morbot_common.testing import wait_for as _wait_for


def twist(vx=0.0, vy=0.0, wz=0.0):
    msg = Twist()
    msg.linear.x, msg.linear.y, msg.angular.z = vx, vy, wz
    return msg


def wait_for(predicate, timeout_s, step_s=0.01):
    """morbot_common.testing.wait_for that also ends when rospy shuts down."""
    return _wait_for(predicate, timeout_s, step_s, stop=rospy.is_shutdown)


class CmdVelPublisher(object):
    """Publishes the current Twist at rate_hz from a thread, like a scenario node does.
    last_publish_s: time.monotonic() right after the last publish()."""

    def __init__(self, topic="/cmd_vel", rate_hz=20.0):
        self.pub = rospy.Publisher(topic, Twist, queue_size=1, tcp_nodelay=True)
        self.period_s = 1.0 / rate_hz
        self._msg = None
        self._lock = threading.Lock()
        self.last_publish_s = None
        thread = threading.Thread(target=self._run)
        thread.daemon = True
        thread.start()

    def wait_connected(self, timeout_s=10.0):
        return wait_for(lambda: self.pub.get_num_connections() > 0, timeout_s)

    def drive(self, msg):
        with self._lock:
            self._msg = msg

    def silence(self):
        """Stop publishing; returns the monotonic time of the last message sent."""
        with self._lock:
            self._msg = None
            return self.last_publish_s

    def _run(self):
        while not rospy.is_shutdown():
            with self._lock:
                if self._msg is not None:
                    self.pub.publish(self._msg)
                    self.last_publish_s = time.monotonic()
            time.sleep(self.period_s)


class RosoutWatcher(object):
    """Collects (level, node, text) of every /rosout message (rostest starts no rosout node, so
    there is no /rosout_agg; every node publishes its log lines on /rosout itself)."""

    def __init__(self):
        self.lines = []
        rospy.Subscriber("/rosout", Log, lambda m: self.lines.append((m.level, m.name, m.msg)))

    def errors(self, node="/jetbot_controller"):
        return [text for level, name, text in self.lines if level >= Log.ERROR and name == node]


def node_pid(node_name, skip_cache=False):
    """Process id of a running ROS node, from its XML-RPC API (skip_cache: ask the master for
    the node's address again, e.g. after a respawn)."""
    uri = rosnode.get_api_uri(rosgraph.Master("/controller_test"), node_name, skip_cache=skip_cache)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/controller_test")
    if code != 1:
        raise RuntimeError("getPid failed for %s" % node_name)
    return pid


def wait_for_new_pid(node_name, old_pid, timeout_s=10.0):
    """The pid of node_name once it is a process other than old_pid (respawned), or None."""
    def new():
        try:
            pid = node_pid(node_name, skip_cache=True)
        except Exception:
            return None
        return pid if pid != old_pid else None
    return wait_for(new, timeout_s, 0.05)


def wait_for_node(node_name, timeout_s=15.0):
    def up():
        try:
            return node_pid(node_name)
        except Exception:
            return None
    return wait_for(up, timeout_s, 0.1)
