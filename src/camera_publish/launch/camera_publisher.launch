<launch>
  <!-- camera_publisher with the defaults of config/camera_publisher.yaml; include it from a
       scenario launch file and override what you need, e.g.
       <include file="$(find camera_publish)/launch/camera_publisher.launch">
         <arg name="camera_type" value="webcam"/>
       </include> -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="camera_type" default="jetbot"/>
  <arg name="width" default="640"/>
  <arg name="height" default="480"/>
  <arg name="fps" default="30"/>
  <arg name="flip" default="0"/>
  <arg name="device" default="0"/>
  <arg name="file" default=""/>
  <arg name="url" default=""/>
  <arg name="pipeline" default=""/>
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="camera_publish" type="camera_publisher.py" name="camera_publisher" output="screen">
    <rosparam command="load" file="$(find camera_publish)/config/camera_publisher.yaml"/>
    <param name="camera_type" value="$(arg camera_type)"/>
    <param name="width" value="$(arg width)"/>
    <param name="height" value="$(arg height)"/>
    <param name="fps" value="$(arg fps)"/>
    <param name="flip" value="$(arg flip)"/>
    <param name="device" value="$(arg device)"/>
    <param name="file" value="$(arg file)"/>
    <param name="url" value="$(arg url)"/>
    <param name="pipeline" value="$(arg pipeline)"/>
  </node>
  </group>
</launch>
