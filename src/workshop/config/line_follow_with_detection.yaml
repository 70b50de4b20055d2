# line_follow_with_detection (scripts/line_follow_with_detection.py) - Looking For Something On
# The Line. Loaded by launch/line_follow_with_detection.launch. Follows the line exactly like
# line_follower (same parameters, see line_follow.yaml) and stops for a detected target.

# Class id to stop for (SSD COCO ids, detectnet/data/ssd_coco_labels.txt: 1 = person).
target_id: 1
# Minimum detection score 0..1 (0 = any detection detectnet publishes, as the workshop).
min_score: 0.0
# Resume following once the target has been gone this many seconds; negative = never (workshop).
resume_after_s: -1.0
# Warn when /detections/info has been silent this long (seconds).
detector_timeout_s: 2.0

# The line: the workshop used a yellow band H20-30 S100-255 V100-255 here.
line_color: yellow
hsv_ranges: [[20, 100, 100, 30, 255, 255]]
kp: 0.001
damping: 1.0
linear_speed: 0.15
max_angular_z: 1.0
roi_top_fraction: 0.8
blur_ksize_px: 5
erode_iterations: 2
dilate_iterations: 2
mask_threshold: 127
min_area_px: 0.0
frame_timeout_s: 0.5
