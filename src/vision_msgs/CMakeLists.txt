cmake_minimum_required(VERSION 3.0.2)
project(vision_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs sensor_msgs)

add_message_files(FILES
  BoundingBox2D.msg
  BoundingBox2DArray.msg
  BoundingBox3D.msg
  Classification2D.msg
  Classification3D.msg
  Detection2D.msg
  Detection2DArray.msg
  Detection3D.msg
  Detection3DArray.msg
  ObjectHypothesis.msg
  ObjectHypothesisWithPose.msg
  VisionInfo.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  add_rostest(test/wire_md5.test)
endif()
