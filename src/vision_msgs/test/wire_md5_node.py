#!/usr/bin/env python3
"""A subscriber that checks what arrives on the wire from a publishing node.

The md5 sums are those of the real ROS 1 vision_msgs 0.0.x nodes (NVIDIA's ros_deep_learning
publishes them); a subscriber built against those packages only connects when they match.
"""
import unittest

import rospy
import rostest
from vision_msgs.msg import Detection2DArray

REAL_VISION_MSGS_MD5 = "402071f61477de256df9f1aa45e6e4c8"


class WireCompatibility(unittest.TestCase):
    def test_detection_array_arrives_with_the_real_md5_and_fields(self):
        raw = rospy.wait_for_message("/detections/info", rospy.AnyMsg, timeout=15.0)
        header = raw._connection_header
        self.assertEqual(header["md5sum"], REAL_VISION_MSGS_MD5)
        self.assertEqual(header["type"], "vision_msgs/Detection2DArray")

        msg = rospy.wait_for_message("/detections/info", Detection2DArray, timeout=15.0)
        self.assertEqual(len(msg.detections), 1)
        det = msg.detections[0]
        self.assertEqual(det.results[0].id, 1)
        self.assertAlmostEqual(det.results[0].score, 0.87, places=6)
        self.assertAlmostEqual(det.bbox.center.x, 320.5)
        self.assertAlmostEqual(det.bbox.center.y, 240.25)
        self.assertEqual((det.bbox.size_x, det.bbox.size_y), (100.0, 200.0))
        self.assertEqual(det.header.frame_id, "camera")
        self.assertGreater(msg.header.stamp.to_sec(), 0.0)


if __name__ == "__main__":
    rospy.init_node("test_wire_md5")
    rostest.rosrun("vision_msgs", "test_wire_md5", WireCompatibility)
