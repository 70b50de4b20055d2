<launch>
  <!-- Only the MQTT broker of follow-me (mosquitto), e.g. on the robot while the vision program
       runs on a laptop:  roslaunch workshop follow_me_broker.launch bind_address:=0.0.0.0 username:=... password_file:=...
       Bound to 127.0.0.1 by default. -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="port" default="1883"/>
  <arg name="bind_address" default="127.0.0.1"/>
  <arg name="username" default=""/>
  <arg name="password_file" default=""/>  <!-- file holding the password -->
  <arg name="certfile" default=""/>
  <arg name="keyfile" default=""/>
  <arg name="cafile" default=""/>
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="workshop" type="follow_me_broker.py" name="follow_me_broker" output="screen">
    <param name="port" value="$(arg port)"/>
    <param name="bind_address" value="$(arg bind_address)"/>
    <param name="username" value="$(arg username)"/>
    <param name="password_file" value="$(arg password_file)"/>
    <param name="certfile" value="$(arg certfile)"/>
    <param name="keyfile" value="$(arg keyfile)"/>
    <param name="cafile" value="$(arg cafile)"/>
  </node>
  </group>
</launch>
