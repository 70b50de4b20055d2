# line_follower (scripts/line_follow.py) - Follow The Line. Loaded by launch/line_follow.launch
# (and first by launch/line_follow_with_detection.launch). Declarations (type, range, unit) of the
# tunables: cfg/LineFollow.cfg; change them live with dynparam or the /tune page.
# Units: angular.z and linear.x are JetBot motor values (left = x - z, right = x + z, in -1..1).

# Colour of the painted line: yellow | black | red | blue (unknown -> warning, yellow).
#   yellow H10-40 S100-255 V100-255, black H0-180 S0-255 V0-50,
#   red H0-10 and H170-180 S120-255 V70-255 (both ends of the hue circle), blue H94-126 S80-255 V2-255
line_color: yellow
# Custom HSV bands (OpenCV: H 0..180, S/V 0..255), each [h_lo, s_lo, v_lo, h_hi, s_hi, v_hi];
# non-empty overrides line_color. Example for a green tape: [[45, 80, 60, 85, 255, 255]]
hsv_ranges: []

# P gain: angular.z = -kp * (cx - W/2), motor units per pixel of centroid error.
kp: 0.001
# Low-pass: a = damping * a + (1 - damping) * a_prev; 1 = no filtering, smaller = smoother.
damping: 1.0
# Forward command while the line is in view (motor value; 0.15 ~ 0.09 m/s on a JetBot).
linear_speed: 0.15
# |angular.z| limit (motor value).
max_angular_z: 1.0

# Region of interest: only rows below this fraction of the image height are searched
# (0 = whole frame as the workshop; 0.5 = lower half: steer by the line just ahead).
roi_top_fraction: 0.8
# Pipeline constants of the workshop.
blur_ksize_px: 5
erode_iterations: 2
dilate_iterations: 2
# The blurred mask is re-binarised at this level before erode/dilate (0 = the workshop, where
# isolated specks of line colour survive as blobs; 127 drops them).
mask_threshold: 127
# Contours smaller than this (pixels) count as no line (0 = only a zero-area contour).
min_area_px: 0.0

# No camera frame for this long -> zero Twist (seconds).
frame_timeout_s: 0.5
# Seconds between those checks.
watchdog_period_s: 0.2
