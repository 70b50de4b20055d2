<launch>
  <!-- segnet_node alone: floor segmentation of /camera/image_raw.
       roslaunch segnet segnet.launch                      (appearance-based, no network)
       roslaunch segnet segnet.launch method:=network model_path:=/path/to/fcn_resnet18_sun.onnx -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="config" default="$(find segnet)/config/segnet_node.yaml"/>
  <arg name="method" default="appearance"/>
  <arg name="model_path" default=""/>
  <arg name="image_transport" default="raw"/>     <!-- raw | compressed (camera/image_raw/compressed, JPEG) -->
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="segnet" type="segnet_ros_node.py" name="segnet_node" output="screen">
    <param name="image_transport" value="$(arg image_transport)"/>
    <rosparam file="$(arg config)" command="load"/>
    <param name="method" value="$(arg method)"/>
    <param name="model_path" value="$(arg model_path)"/>
  </node>
  </group>
</launch>
