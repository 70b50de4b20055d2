<?xml version="1.0"?>
<package format="2">
  <name>posenet</name>
  <version>0.1.0</version>
  <description>posenet_ros_node.py and the posenet/Pose2DArray message: multi-person 2D keypoints.</description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>rospy</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>vision_msgs</depend>
  <depend>morbot_common</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>sim_bot</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>python3-skimage</test_depend>
</package>
