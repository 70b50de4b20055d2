# follow_me_vision (vision side of follow-me, src/workshop/docs/follow_me.md). Pixels are in a
# 640x480 frame (boxes from other frame sizes are scaled first), times in seconds. Loaded by
# launch/follow_me.launch.

person_class_id: 1               # "person" in the SSD COCO labels
min_score: 0.45                  # detections below this confidence are ignored (NanoDet scores; sim and robot alike)
max_disappeared_frames: 30       # ~2 s at 12-14 fps before the target counts as lost
duplicate_overlap: 0.8           # a person box this much inside a better one is the same person twice: dropped
max_match_distance_px: 120.0     # a box farther than this (or 0.75 x the box width) is a new person
acquire_timeout_s: 5.0           # after an outside "activate": wait this long for a person
missing_stop_after_s: 0.4        # target unseen this long -> "stop" (keeps the robot activated, not driving blind)
missing_stop_period_s: 1.0       # ... repeated this often while it stays unseen
search_max_s: 2.0                # target last seen off-centre: turn that way this long first (0 = never)
search_angle_deg: 20             # angle sent while turning (15..28 = the follower's slow in-place rotation)
reacquire_single_person: true    # the only person in view after the target vanished becomes the target

# activation / deactivation gesture: arms widened and closed three times
gesture_cycles: 3
gesture_window_s: 6.0            # the oscillations must fit in this window
gesture_widen_ratio: 1.25        # box aspect (w/h) this much above the person's usual: arms out
gesture_narrow_ratio: 1.10       # back below this: arms closed
gesture_max_wide_s: 3.0          # a longer wide phase is not part of the gesture
gesture_max_height_change: 0.2   # box height changing more than this between frames (occlusion, crop): count restarts
gesture_max_shift_fraction: 0.35 # box centre jumping more than this x its width between frames: count restarts
gesture_min_edge_balance: 0.2    # width changing on one side of the box only (something beside the person): frame left out
gesture_edge_margin_px: 3.0      # boxes cut by the left/right frame edge are not used for the gesture

# commands from the target's box (src/workshop/docs/follow_me.md)
backward_bottom_px: 465.0        # bottom edge at or below this line -> backward
stop_bottom_px: 450.0            # 450..465 -> stop (and remember when)
stop_hold_s: 0.7                 # no turning/forward commands this long after a stop
left_of_px: 310.0                # centroid x below -> left
right_of_px: 330.0               # centroid x above -> right

# safety checks
collision_stop_probability: 0.8  # another object this likely in the way -> stop
collision_warn_probability: 0.5  # ... this likely -> warning in the log

detections_timeout_s: 1.0        # following and no /detections/info this long: "stop" (each second)
log_throttle_s: 2.0
detections_topic: detections/info
image_size_topic: image_size
mqtt_qos: 1
mqtt_reconnect_min_s: 0.5
mqtt_reconnect_max_s: 2.0
# --- MQTT hardening (docs/security.md) ----------------------------------------------------
mqtt_estop_topic: robot/estop    # every message here is an emergency stop (read on its own connection)
mqtt_estop_qos: 1
mqtt_max_payload_bytes: 4096     # larger payloads are refused before parsing
mqtt_max_depth: 8                # JSON nested deeper is refused before parsing (a command is 1 level)
mqtt_rate_limit_per_s: 100.0     # messages decoded per second (0: no limit); emergency_stop always passes
mqtt_rate_burst: 50              # ... arriving at once
mqtt_silent_timeout_s: 5.0       # a client that has heard nothing (not even its heartbeat) this long is replaced
mqtt_password_file: ""           # file with the password on its first line (with mqtt_username); never the password itself
