<launch>
  <!-- Smoke launch: a node publishing a vision_msgs/Detection2DArray, and rostopic echoing it.
       Proves the workspace builds, the messages load and roslaunch finds our nodes. -->
  <node pkg="vision_msgs" type="publish_sample_detections.py" name="sample_detections"/>
  <node pkg="rostopic" type="rostopic" name="echo_detections" output="screen"
        args="echo -n 3 /detections/info/detections[0]/bbox"/>
</launch>
