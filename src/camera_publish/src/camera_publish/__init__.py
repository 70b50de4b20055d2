"""camera_publisher.py: CSI camera, webcam or file to /camera/image_raw and /image_size."""
