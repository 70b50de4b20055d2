# Keypoints of the people seen in one camera frame, in pixels (x right, y down).
#
# The top-level arrays describe the main person (the largest, most confident one), so that
# workshop scripts can read msg.keypoints[i].x, msg.keypoints[i].y and msg.keypoint_names[i].
# They are parallel arrays and only list keypoints above the threshold: when nobody is seen
# they are empty. Keypoint names and ids follow PoseNet resnet18-body:
#   0 nose, 1 left_eye, 2 right_eye, 3 left_ear, 4 right_ear, 5 left_shoulder,
#   6 right_shoulder, 7 left_elbow, 8 right_elbow, 9 left_wrist, 10 right_wrist, 11 left_hip,
#   12 right_hip, 13 left_knee, 14 right_knee, 15 left_ankle, 16 right_ankle, 17 neck
# "left" is the subject's left: on a frontal face left_eye has the larger image x.
std_msgs/Header header             # stamp and frame_id of the input image
geometry_msgs/Pose2D[] keypoints   # main person: x, y in pixels; theta unused (0)
string[] keypoint_names            # main person: name of keypoints[i]
int32[] keypoint_ids               # main person: id of keypoints[i] (0..17)
float32[] scores                   # main person: confidence of keypoints[i], 0..1
Person2D[] people                  # every person in the frame, main person first
