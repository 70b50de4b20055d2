# One person's 2D pose in an image (pixels, x right, y down).
# keypoints, keypoint_names, keypoint_ids and scores are parallel arrays; only keypoints
# above the node's threshold are listed, so keypoint_names tells which ones are present.
int32 id                           # index of this person in the frame (0 = main person)
float32 score                      # overall pose confidence, 0..1
vision_msgs/BoundingBox2D bbox     # box around the person, pixels
geometry_msgs/Pose2D[] keypoints   # x, y in pixels; theta unused (0)
string[] keypoint_names            # e.g. "nose", "left_eye" (the subject's left)
int32[] keypoint_ids               # 0..17 in the PoseNet resnet18-body order
float32[] scores                   # per-keypoint confidence, 0..1
