<launch>
  <!-- MJPEG streaming of image topics: http://<robot-ip>:<port>/stream?topic=/camera/image_raw
       Include it from a scenario launch file:
       <include file="$(find web_video_server)/launch/web_video_server.launch">
         <arg name="port" value="8080"/>
       </include> -->
  <arg name="port" default="8080"/>
  <arg name="address" default="0.0.0.0"/>
  <node pkg="web_video_server" type="web_video_server" name="web_video_server" output="screen">
    <rosparam command="load" file="$(find web_video_server)/config/web_video_server.yaml"/>
    <param name="port" value="$(arg port)"/>
    <param name="address" value="$(arg address)"/>
  </node>
</launch>
