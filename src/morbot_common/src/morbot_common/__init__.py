"""Shared ROS-free helpers of the MorBot workspace: image encodings, parameter loading, throttled logging helpers, the newest-frame buffer."""
