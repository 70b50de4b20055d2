<launch>
  <!-- The pose node alone: /camera/image_raw -> /pose_estimations/info and /overlay.
       roslaunch posenet posenet.launch model_path:=/path/to/model.onnx -->
  <arg name="model_path" default=""/>
  <arg name="threshold" default="0.3"/>
  <arg name="overlay_flags" default="links,keypoints"/>
  <arg name="image_transport" default="raw"/>     <!-- raw | compressed (camera/image_raw/compressed, JPEG) -->
  <node pkg="posenet" type="posenet_ros_node.py" name="posenet_node" output="screen">
    <param name="image_transport" value="$(arg image_transport)"/>
    <rosparam command="load" file="$(find posenet)/config/posenet_node.yaml"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <param name="overlay_flags" value="$(arg overlay_flags)"/>
  </node>
</launch>
