<!-- The JetBot / ROSMASTER motor controller with its deadman watchdog.
     roslaunch jetbot_control_node jetbot_controller.launch driver:=rosmaster port:=/dev/ttyUSB0
     Every parameter is documented in config/jetbot_controller.yaml. -->
<launch>
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="driver" default="jetbot"/>          <!-- jetbot | rosmaster | serial_lr | sim | none -->
  <arg name="port" default="/dev/ttyUSB0"/>      <!-- rosmaster / serial_lr -->
  <arg name="cmd_timeout" default="0.5"/>        <!-- s without /cmd_vel before the motors stop -->
  <arg name="config" default="$(find jetbot_control_node)/config/jetbot_controller.yaml"/>
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="jetbot_control_node" type="jetbot_controller.py" name="jetbot_controller" respawn="true" respawn_delay="0.5" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="driver" value="$(arg driver)"/>
    <param name="port" value="$(arg port)"/>
    <param name="cmd_timeout" value="$(arg cmd_timeout)"/>
  </node>
  </group>
</launch>
