"""A headless kinematic simulator replacing the JetBot / ROSMASTER motors, camera and LiDAR."""
