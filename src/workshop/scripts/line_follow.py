#!/usr/bin/env python3
"""Follow The Line (node `line_follower`): camera -> HSV line detector -> P controller -> cmd_vel.

Subscribes /camera/image_raw; publishes cmd_vel (geometry_msgs/Twist) and
line_follower/overlay_image (the frame with the line contours in green and the centroid dot).
Parameters: see config/line_follow.yaml and src/workshop/docs/follow_the_line.md.
"""
import rospy

from workshop.line_node import LineFollowNode


def main():
    rospy.init_node("line_follower")
    LineFollowNode()
    rospy.spin()


if __name__ == "__main__":
    main()
