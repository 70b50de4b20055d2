<?xml version="1.0"?>
<package format="2">
  <name>detectnet</name>
  <version>0.1.0</version>
  <description>detectnet_ros_node.py: offline COCO object detection to vision_msgs/Detection2DArray and an overlay image.</description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>rospy</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>vision_msgs</depend>
  <depend>morbot_common</depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-rospkg</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>sim_bot</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>python3-matplotlib</test_depend>
  <test_depend>python3-skimage</test_depend>
  <test_depend>rosgraph_msgs</test_depend>
</package>
