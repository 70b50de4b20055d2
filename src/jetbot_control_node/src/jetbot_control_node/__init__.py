"""jetbot_controller.py: /cmd_vel to the motors (JetBot MotorHAT, Yahboom ROS expansion board over serial), with a deadman watchdog."""
