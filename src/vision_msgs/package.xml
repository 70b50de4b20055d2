<?xml version="1.0"?>
<package format="2">
  <name>vision_msgs</name>
  <version>0.0.2</version>
  <description>
    Messages for computer-vision results (detections, classifications), wire-compatible with
    ROS 1 vision_msgs 0.0.x (melodic/noetic): same definitions, same md5 sums. Debian does not
    ship vision_msgs, so the workspace carries its own copy of the definitions.
  </description>
  <maintainer email="maintainers@morbot-workshop.org">MorBot Workshop Team</maintainer>
  <license>Apache-2.0</license>
  <author email="maintainers@morbot-workshop.org">MorBot Workshop Team</author>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
</package>
