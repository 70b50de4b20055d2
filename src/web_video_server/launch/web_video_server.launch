<launch>
  <!-- MJPEG streaming of image topics: http://<robot-ip>:<port>/stream?topic=/camera/image_raw
       Include it from a scenario launch file:
       <include file="$(find web_video_server)/launch/web_video_server.launch">
         <arg name="port" value="8080"/>
       </include> -->
  <arg name="ns" default=""/>                     <!-- robot namespace ("r1", under $ROS_NAMESPACE); empty: the root -->
  <arg name="robot_ns" value="$(eval ns if ns.startswith('/') else '/' + '/'.join(p for p in (optenv('ROS_NAMESPACE', '').strip('/'), ns.strip('/')) if p))"/>
  <arg name="port" default="8080"/>
  <arg name="address" default="0.0.0.0"/>
  <group ns="$(arg robot_ns)">   <!-- every node below lives in the robot namespace -->
  <node pkg="web_video_server" type="web_video_server" name="web_video_server" output="screen">
    <rosparam command="load" file="$(find web_video_server)/config/web_video_server.yaml"/>
    <param name="port" value="$(arg port)"/>
    <param name="address" value="$(arg address)"/>
  </node>
  </group>
</launch>
