#!/usr/bin/env python3
"""Publishes one known Detection2DArray at 10 Hz on /detections/info (test fixture)."""
import rospy
from vision_msgs.msg import BoundingBox2D, Detection2D, Detection2DArray, ObjectHypothesisWithPose


def sample_array(stamp):
    det = Detection2D()
    det.header.stamp = stamp
    det.header.frame_id = "camera"
    det.results.append(ObjectHypothesisWithPose(id=1, score=0.87))
    det.bbox = BoundingBox2D()
    det.bbox.center.x, det.bbox.center.y = 320.5, 240.25
    det.bbox.size_x, det.bbox.size_y = 100.0, 200.0
    msg = Detection2DArray(detections=[det])
    msg.header = det.header
    return msg


def main():
    rospy.init_node("sample_detections")
    pub = rospy.Publisher("/detections/info", Detection2DArray, queue_size=1)
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        pub.publish(sample_array(rospy.Time.now()))
        rate.sleep()


if __name__ == "__main__":
    main()
