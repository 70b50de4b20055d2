<?xml version="1.0"?>
<package format="2">
  <name>camera_publish</name>
  <version>0.1.0</version>
  <description>camera_publisher.py: CSI camera, webcam or file to /camera/image_raw and /image_size.</description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>morbot_common</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>web_video_server</test_depend>
  <test_depend>python3-psutil</test_depend>
</package>
