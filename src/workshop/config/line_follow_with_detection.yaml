# line_follow_with_detection (scripts/line_follow_with_detection.py) - Looking For Something On
# The Line. launch/line_follow_with_detection.launch loads config/line_follow.yaml first (the
# line follower's parameters, the same for both nodes), then this file: only what differs.
# Declarations (type, range, unit): cfg/LineFollowWithDetection.cfg.

# Class id to stop for (SSD COCO ids, detectnet/data/ssd_coco_labels.txt: 1 = person).
target_id: 1
# Minimum detection score 0..1 (0 = any detection detectnet publishes, as the workshop).
min_score: 0.0
# Resume following once the target has been gone this many seconds; negative = never (workshop).
resume_after_s: -1.0
# Warn when /detections/info has been silent this long (seconds).
detector_timeout_s: 2.0

# The line: the workshop used a yellow band H20-30 S100-255 V100-255 here.
hsv_ranges: [[20, 100, 100, 30, 255, 255]]
