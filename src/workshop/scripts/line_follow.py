#!/usr/bin/env python3
"""Follow The Line (node `line_follower`): camera -> HSV line detector -> P controller -> cmd_vel.

Subscribes /camera/image_raw; publishes cmd_vel (geometry_msgs/Twist) and
line_follower/overlay_image (the frame with the line contours in green and the centroid dot).
Tunables: cfg/LineFollow.cfg (live: dynparam, /tune; ~save_params, ~reset_params), shipped in
config/line_follow.yaml; see src/workshop/docs/follow_the_line.md.
"""
import rospy

from workshop.cfg import LineFollowConfig
from workshop.line_node import LineFollowNode


def main():
    rospy.init_node("line_follower")
    LineFollowNode(LineFollowConfig)
    rospy.spin()


if __name__ == "__main__":
    main()
