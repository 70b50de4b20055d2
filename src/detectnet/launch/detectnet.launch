<launch>
  <!-- The detector alone: /camera/image_raw -> /detections/info and /detections/overlay.
       roslaunch detectnet detectnet.launch threshold:=0.6 model_path:=/path/to/model.onnx -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="model_name" default="nanodet"/>
  <arg name="model_path" default=""/>
  <arg name="threshold" default="0.5"/>
  <arg name="overlay_flags" default="box,labels,conf"/>
  <arg name="input_topic" default="camera/image_raw"/>
  <arg name="image_transport" default="raw"/>     <!-- raw | compressed (camera/image_raw/compressed, JPEG) -->
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="detectnet" type="detectnet_ros_node.py" name="detectnet" output="screen">
    <param name="image_transport" value="$(arg image_transport)"/>
    <rosparam command="load" file="$(find detectnet)/config/detectnet.yaml"/>
    <param name="model_name" value="$(arg model_name)"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <param name="overlay_flags" value="$(arg overlay_flags)"/>
    <param name="input_topic" value="$(arg input_topic)"/>
  </node>
  </group>
</launch>
