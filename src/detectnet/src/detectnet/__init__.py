"""detectnet_ros_node.py: offline COCO object detection to vision_msgs/Detection2DArray and an overlay image."""
