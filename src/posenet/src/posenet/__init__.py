"""posenet_ros_node.py and the posenet/Pose2DArray message: multi-person 2D keypoints."""
