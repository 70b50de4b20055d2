# A list of 2D bounding boxes in one image.
std_msgs/Header header
BoundingBox2D[] boxes
