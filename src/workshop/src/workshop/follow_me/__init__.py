"""Follow-me with LiDAR fusion over MQTT (src/workshop/docs/follow_me.md), ROS-free logic.

vision side:  tracker (stable person ids), gesture (arm widen/close x3), safety (collision and
              target-switch checks), vision_rules (box -> command), vision (the whole pipeline)
robot side:   lidar (scan sectors, front distance), follower (command state machine)
both:         protocol (the JSON on robot/control), mqtt_link (reconnecting paho client),
              csv_log (the CSV logs the plot tool reads)
"""
