# camera_publisher parameters (loaded by launch/camera_publisher.launch; args there override).
camera_type: jetbot        # jetbot (CSI, nvarguscamerasrc) | webcam | file | gstreamer | url
width: 640                 # output width, px (frames of another size are resized); 0 = source width
height: 480                # output height, px; 0 = source height
fps: 30.0                  # frame rate, Hz (CSI sensor mode rate; pacing of file sources)
flip: 0                    # nvvidconv flip-method: 0 none, 2 rotate 180, 4 mirror, 6 upside down, ...
frame_id: camera           # header.frame_id of the images
device: 0                  # webcam: V4L2 index (0) or path (/dev/video0)
file: ""                   # file: a video or an image file (an image repeats at fps)
loop: true                 # file: rewind a video at its end
pipeline: ""               # gstreamer: a full pipeline ending in appsink (BGR)
url: ""                    # url: rtsp://... or http://... stream (OpenCV/FFmpeg)
sensor_id: 0               # jetbot: CSI port
capture_width: 1640        # jetbot: sensor mode width, px (1640x1232 = full field of view at 30 fps)
capture_height: 1232       # jetbot: sensor mode height, px
timeout_s: 5.0             # url: open/read timeout, s
retry_initial_s: 0.5       # first retry delay after a failed open, s (doubles each time)
retry_max_s: 5.0           # cap of the retry delay, s
failures_before_reopen: 3  # failed reads in a row before the source is closed and reopened
image_size_period_s: 1.0   # /image_size is latched and also re-sent with this period, s (0 = only on change)
jpeg_quality: 80           # JPEG quality (1-100) of camera/image_raw/compressed, encoded only while subscribed
