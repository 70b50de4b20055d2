"""MJPEG streaming of image topics over HTTP, API-compatible with RobotWebTools web_video_server."""
