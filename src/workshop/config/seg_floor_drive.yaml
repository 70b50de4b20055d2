# The Floor Is NOT Lava: parameters of seg_floor_drive.py (node seg_drive), loaded by launch/TFINL_demo.launch.
# The law (SPEC 5.3), with (cx, cy) the floor centroid and (W/2, H) the bottom centre of the image:
#   distance = hypot(cx - W/2, cy - H);  distance < safety_distance_px -> stop
#   linear.x = clamp(linear_gain * distance, 0, max_linear);  angular.z = angular_gain * (W/2 - cx) / W
# On the JetBot both are motor values (left = x - z, right = x + z, each in [-1, 1]).
safety_distance_px: 80.0      # px: the floor's centroid this close to the bottom centre -> stop (dead end)
linear_gain: 0.002            # linear.x per px of distance (the original's value)
max_linear: 1.0               # linear.x limit (motor units; 1.0 ~ 0.63 m/s on the JetBot)
angular_gain: 0.9             # angular.z per unit of (W/2 - cx)/W (the original's value)
max_angular: 1.0              # |angular.z| limit (motor units; the law gives at most 0.45)
use_metric_distance: false    # true: stop/speed from the floor's far end in metres (segnet's camera geometry)
safety_distance_m: 0.25       # m: (metric) the floor ends this close ahead of the lens -> stop
metric_linear_gain: 0.5       # (metric) linear.x per m of floor ahead, up to max_linear
search_turn: false            # true: when blocked, turn in place looking for floor; stop after a full turn
search_angular: 0.1           # angular.z while searching (motor units; + = counter-clockwise)
search_yaw_rate_radps: 1.26   # the robot's yaw rate at search_angular (JetBot: 2*0.63/0.10*0.1); sets the full turn's time
positions_timeout_s: 0.5      # s without a floor estimate (segnet silent) -> stop
watchdog_period_s: 0.1        # s between those checks
cmd_vel_topic: cmd_vel
positions_topic: segnet_estimations/positions
image_size_topic: image_size
