<?xml version="1.0"?>
<package format="2">
  <name>segnet</name>
  <version>0.1.0</version>
  <description>segnet_ros_node.py: floor segmentation to /segnet_estimations/positions and overlays.</description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>morbot_common</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>sim_bot</test_depend>
</package>
