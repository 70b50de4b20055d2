# Look Me In The Eyes: parameters of face_control.py (node face_control), loaded by
# launch/LMITE_demo.launch. Defaults are the workshop's constants. Declarations (type, range,
# unit) of the tunables: cfg/FaceControl.cfg; change them live with dynparam or the /tune page.
record_s: 5.0             # s, record phase after posenet's first message: the face x is averaged into the reference
deadzone_px: 5.0          # px, |reference_x - face_x| below it -> zero Twist
kp: 0.005                 # PID gains on movement_px = reference_x - face_x (angular.z per px)
ki: 0.0
kd: 0.0
output_limit: 0.5         # PID output clamp, +-
scale_distance_px: 100.0  # magnitude scale = min(|movement| / scale_distance_px * scale_gain, scale_max)
scale_gain: 0.5
scale_max: 0.5
keypoints: [nose, left_eye, right_eye]   # averaged into the face x (only those present)
input_timeout_s: 1.0      # s without a pose message -> zero Twist (posenet stopped)
watchdog_period_s: 0.2    # s between those checks
pid_max_dt_s: 1.0         # s, a longer gap between messages restarts the PID's integral/derivative step
# Latency compensation: a pose message shows the face as it was when the frame was captured
# (header stamp); the robot has turned since, on the commands this node sent. Adding the image
# shift those commands caused keeps the loop from overshooting when posenet is slow.
latency_compensation: true
yaw_rate_per_angular_z: 12.6   # rad/s of yaw for angular.z = 1 (JetBot mixing: 2 * 0.63 m/s / 0.10 m)
camera_hfov_deg: 62.0          # horizontal field of view of the camera (JetBot CSI camera, sim_bot)
image_width_px: 640            # used until /image_size arrives
max_compensation_age_s: 2.0    # s; frames older than this (or unstamped) are not compensated
pose_topic: pose_estimations/info
cmd_vel_topic: cmd_vel
image_size_topic: image_size
# Between pose messages the node predicts the face x from its own commands (same model as the
# latency compensation) and stops as soon as the face should be inside the deadzone, instead of
# holding the command until the next pose. Checked at this rate (Hz; 0 = off).
dead_reckoning_rate_hz: 50.0
