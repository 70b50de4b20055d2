<launch>
  <!-- The camera of a Jetson that runs this workspace in a container (docs/install_jetbot.md):
       the host serves the CSI camera as MJPEG on TCP (tools/jetson/host_camera.sh) and this
       camera_publisher reads it (camera_type mjpeg_tcp). The scenario launch files take the
       same: roslaunch workshop FTL_demo.launch camera_type:=mjpeg_tcp -->
  <arg name="ns" default=""/>                     <!-- robot namespace, as in camera_publisher.launch -->
  <arg name="port" default="5000"/>
  <arg name="width" default="640"/>
  <arg name="height" default="480"/>
  <arg name="fps" default="30"/>
  <include file="$(find camera_publish)/launch/camera_publisher.launch">
    <arg name="ns" value="$(arg ns)"/>
    <arg name="camera_type" value="mjpeg_tcp"/>
    <arg name="url" value="tcp://127.0.0.1:$(arg port)"/>
    <arg name="width" value="$(arg width)"/>
    <arg name="height" value="$(arg height)"/>
    <arg name="fps" value="$(arg fps)"/>
  </include>
</launch>
