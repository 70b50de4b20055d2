#!/usr/bin/env python3
"""rostest: 1000 subscribe/leave cycles leave web_video_server's file descriptors and threads
at their baseline, and names that are not listed image topics are never subscribed.

rospy leaves one epoll descriptor behind per unsubscribed topic (ros/ros_comm#2373); without the
node's workaround the count here would grow by ~1000.
"""
import os
import socket
import sys
import threading
import time
import unittest
import xmlrpc.client
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import rosgraph
import rosnode
import rospy
import rostest
from sensor_msgs.msg import Image

from morbot_common.image_codec import array_to_image
from morbot_common.testing import wait_for_web_video_port

PKG = "web_video_server"
TOPICS = ["/wvs_leak/t%d" % i for i in range(16)]
CYCLES = 1000
PARALLEL = 4  # snapshot clients at once: the server lets half its 8 workers wait on snapshots


def http_status(port, path, timeout_s=10.0):
    """Status code of GET path, reading the whole answer (HTTP/1.0, the server closes)."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout_s) as s:
        s.sendall(("GET %s HTTP/1.0\r\n\r\n" % path).encode())
        data = b""
        while True:
            chunk = s.recv(65536)
            if not chunk:
                break
            data += chunk
    return int(data.split(b" ", 2)[1]) if data else 0


def open_and_leave(port, path, wait_s=0.3):
    """A viewer that opens a stream, waits, and leaves."""
    with socket.create_connection(("127.0.0.1", port), timeout=10.0) as s:
        s.sendall(("GET %s HTTP/1.0\r\n\r\n" % path).encode())
        time.sleep(wait_s)


class TestResources(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_web_video_server_resources")
        cls.port = wait_for_web_video_port(30.0)
        api = rosnode.get_api_uri(rosgraph.Master("/test"), "/web_video_server")
        cls.pid = xmlrpc.client.ServerProxy(api).getPid("/test")[2]
        cls.pubs = [rospy.Publisher(t, Image, queue_size=1) for t in TOPICS]
        cls.stop = threading.Event()
        frame = np.full((48, 64, 3), 128, np.uint8)

        def publish():
            while not cls.stop.is_set():
                for pub in cls.pubs:
                    pub.publish(array_to_image(frame, stamp=rospy.Time.now()))
                cls.stop.wait(1.0 / 30)
        cls.thread = threading.Thread(target=publish, daemon=True)
        cls.thread.start()
        time.sleep(1.0)

    @classmethod
    def tearDownClass(cls):
        cls.stop.set()
        cls.thread.join(2.0)

    def usage(self):
        fds = len(os.listdir("/proc/%d/fd" % self.pid))
        threads = len(os.listdir("/proc/%d/task" % self.pid))
        return fds, threads

    def settled_usage(self):
        time.sleep(2.0)  # connections closed, rospy's receive threads ended
        return self.usage()

    def server_subscriptions(self):
        state = rosgraph.Master("/test").getSystemState()
        return sorted(t for t, nodes in state[1] if "/web_video_server" in nodes)

    def test_subscribe_leave_cycles_and_unlisted_names_leave_fds_and_threads_at_baseline(self):
        # Warm up: the first subscriptions start rospy's shared machinery.
        with ThreadPoolExecutor(PARALLEL) as pool:
            warm = list(pool.map(lambda i: http_status(self.port, "/snapshot?topic=%s" % TOPICS[i % 16]),
                                 range(32)))
        self.assertEqual(warm, [200] * 32)
        base_fds, base_threads = self.settled_usage()
        t0 = time.monotonic()
        with ThreadPoolExecutor(PARALLEL) as pool:
            statuses = list(pool.map(lambda i: http_status(self.port, "/snapshot?topic=%s" % TOPICS[i % 16]),
                                     range(CYCLES)))
        cycle_s = time.monotonic() - t0
        peak_fds, peak_threads = self.usage()
        fds, threads = self.settled_usage()
        print("%d snapshot subscribe/leave cycles in %.1f s: fds %d -> %d (right after: %d), "
              "threads %d -> %d (right after: %d)"
              % (CYCLES, cycle_s, base_fds, fds, peak_fds, base_threads, threads, peak_threads))
        self.assertEqual(statuses.count(200), CYCLES, "every cycle got a frame (so it subscribed)")
        self.assertLessEqual(fds, base_fds + 3)
        self.assertLessEqual(threads, base_threads + 2)
        self.assertEqual([t for t in self.server_subscriptions() if t.startswith("/wvs_leak")], [])

        # Names that are not listed image topics: no subscription, nothing kept.
        with ThreadPoolExecutor(8) as pool:
            list(pool.map(lambda i: open_and_leave(self.port, "/stream?topic=/wvs_leak/none%d" % i, 0.3),
                          range(150)))
            illegal = list(pool.map(lambda i: http_status(self.port, "/stream?topic=/bad%%20name%d" % i),
                                    range(150)))
            self.assertIn(404, [http_status(self.port, "/stream?topic=/rosout")])
            self.assertEqual(self.server_subscriptions(), [], "unlisted or illegal names were subscribed")
        fds2, threads2 = self.settled_usage()
        print("300 requests for unlisted/illegal names: fds %d, threads %d" % (fds2, threads2))
        self.assertEqual(set(illegal), {400})
        self.assertLessEqual(fds2, base_fds + 3)
        self.assertLessEqual(threads2, base_threads + 2)


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_web_video_server_resources", TestResources, sys.argv)
