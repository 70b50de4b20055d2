"""Record every message of a topic with its receipt time (rospy; for tests and robot checks).

    images = TopicRecorder("/camera/image_raw", Image)
    images.wait_for(30, timeout_s=5.0)        # True once 30 messages arrived
    frames = images.since(t0)                 # [(receipt time s, msg), ...] received at or after t0
    images.close()
"""
import threading
import time

import rospy


class TopicRecorder:
    """Keeps every message of `topic` (type `kind`) with its wall-clock receipt time."""

    def __init__(self, topic, kind, queue_size=200):
        self.msgs = []
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, kind, self._cb, queue_size=queue_size,
                                    buff_size=2 ** 24)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append((time.time(), msg))

    def wait_for(self, count, timeout_s, poll_s=0.02):
        """True once at least `count` messages have arrived, False after timeout_s."""
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            with self.lock:
                if len(self.msgs) >= count:
                    return True
            time.sleep(poll_s)
        return False

    def snapshot(self):
        """Every (receipt time, msg) so far."""
        with self.lock:
            return list(self.msgs)

    def since(self, t0):
        """The (receipt time, msg) pairs received at or after t0 (time.time() seconds)."""
        with self.lock:
            return [(t, m) for t, m in self.msgs if t >= t0]

    def close(self):
        self.sub.unregister()
