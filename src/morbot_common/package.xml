<?xml version="1.0"?>
<package format="2">
  <name>morbot_common</name>
  <version>0.1.0</version>
  <description>Shared ROS-free helpers of the MorBot workspace: image encodings, parameter loading, throttled logging helpers, the newest-frame buffer.</description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_srvs</depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-onnxruntime-pip</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
</package>
