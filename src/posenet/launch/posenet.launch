<launch>
  <!-- The pose node alone: /camera/image_raw -> /pose_estimations/info and /overlay.
       roslaunch posenet posenet.launch model_path:=/path/to/model.onnx -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="model_path" default=""/>
  <arg name="threshold" default="0.3"/>
  <arg name="overlay_flags" default="links,keypoints"/>
  <arg name="image_transport" default="raw"/>     <!-- raw | compressed (camera/image_raw/compressed, JPEG) -->
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="posenet" type="posenet_ros_node.py" name="posenet_node" output="screen">
    <param name="image_transport" value="$(arg image_transport)"/>
    <rosparam command="load" file="$(find posenet)/config/posenet_node.yaml"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <param name="overlay_flags" value="$(arg overlay_flags)"/>
  </node>
  </group>
</launch>
