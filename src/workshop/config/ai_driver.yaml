# Follow the Leader: parameters of ai_driver.py (node AI_driver), loaded by launch/FTL_demo.launch.
# The law (docs/scenarios.md): angular.z = -angular_gain * (center_x - width/2)
#                     linear.x  = -linear_gain * ((size_x + size_y)/2 - desired_size_fraction * width)
# On the JetBot both are motor values (left = x - z, right = x + z, each in [-1, 1]).
target_id: 1                  # class to follow: an id of detectnet/data/ssd_coco_labels.txt (1 person, 18 dog, 47 cup, ...) or a name ("dog")
angular_gain: 0.0005          # angular.z per px of horizontal error (the original's value)
# The original's 0.0009 moves a JetBot at ~0.015 m/s when the person is 0.3 m too far (time constant
# ~20 s; in sim_bot it never keeps up with a walking person). 0.02 settles in ~2 s and keeps a person
# walking at 0.4 m/s within ~0.35 m (measured in sim_bot, room_person_walk). Set 0.0009 for the original.
linear_gain: 0.02             # linear.x per px of box-size error
desired_size_fraction: 0.4    # desired box size (size_x + size_y)/2 as a fraction of the image width (0.4 -> 256 px at 640)
max_linear: 0.7               # |linear.x| limit forward (motor units on the JetBot; 0.7 ~ 0.44 m/s)
max_reverse: 0.3              # limit backward when the target is too close
max_angular: 0.5              # |angular.z| limit (0.5 ~ 6 rad/s on the JetBot)
min_score: 0.0                # ignore detections below this score (detectnet's threshold applies first)
stale_timeout_s: 1.0          # s: detections older than this (image stamp), or none for this long -> stop
reacquire_radius_px: 120.0    # px: a box this close to the last target's centre is the same target
memory_s: 1.0                 # s the last target's position is remembered (else the largest box is taken)
watchdog_period_s: 0.1        # s between checks for a silent detector (zero Twists while it is silent)
cmd_vel_topic: cmd_vel        # output (relative: /cmd_vel at the root namespace)
detections_topic: detections/info
image_size_topic: image_size
hold_size_fraction: 0.8        # box this big (fraction of the width, 2x desired), or cut by the top/bottom edge: person up close -> hold still facing them (0 = off)
hold_when_cut: true            # a box cut by the top/bottom edge counts as up close (false: only hold_size_fraction; for a camera that cuts heads at the following distance)
