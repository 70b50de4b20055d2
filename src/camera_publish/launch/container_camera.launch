<launch>
  <!-- The camera of a Jetson that runs this workspace in a container (docs/install_jetbot.md):
       the host serves the CSI camera as MJPEG on TCP (tools/jetson/host_camera.sh) and this
       camera_publisher reads it through GStreamer. The pipeline is the one
       camera_publish.sources.tcp_mjpeg_client_pipeline(port) builds. -->
  <arg name="port" default="5000"/>
  <arg name="width" default="640"/>
  <arg name="height" default="480"/>
  <arg name="fps" default="30"/>
  <include file="$(find camera_publish)/launch/camera_publisher.launch">
    <arg name="camera_type" value="gstreamer"/>
    <arg name="pipeline" value="tcpclientsrc host=127.0.0.1 port=$(arg port) ! multipartdemux ! jpegdec ! videoconvert ! video/x-raw, format=(string)BGR ! appsink drop=true max-buffers=1 sync=false"/>
    <arg name="width" value="$(arg width)"/>
    <arg name="height" value="$(arg height)"/>
    <arg name="fps" value="$(arg fps)"/>
  </include>
</launch>
