<?xml version="1.0"?>
<package format="2">
  <name>web_video_server</name>
  <version>0.1.0</version>
  <description>MJPEG streaming of image topics over HTTP, API-compatible with RobotWebTools web_video_server.</description>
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
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rostopic</test_depend>
</package>
