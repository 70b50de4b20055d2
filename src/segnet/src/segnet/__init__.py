"""segnet_ros_node.py: floor segmentation to /segnet_estimations/positions and overlays."""
