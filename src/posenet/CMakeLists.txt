cmake_minimum_required(VERSION 3.0.2)
project(posenet)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs sensor_msgs geometry_msgs vision_msgs dynamic_reconfigure)
catkin_python_setup()

file(GLOB _msg_files RELATIVE ${PROJECT_SOURCE_DIR}/msg CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/msg/*.msg)
add_message_files(FILES ${_msg_files})
generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs vision_msgs)

# cfg/PoseNet.cfg: the declaration of the live-tunable thresholds (dynamic_reconfigure).
generate_dynamic_reconfigure_options(cfg/PoseNet.cfg)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs sensor_msgs geometry_msgs vision_msgs)

# Every node script gets a devel/lib/posenet/ wrapper that runs the build's Python.
file(GLOB _node_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py)
if(_node_scripts)
  catkin_install_python(PROGRAMS ${_node_scripts} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()
install(DIRECTORY launch config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  file(GLOB _rostests RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/test/*.test)
  foreach(_t ${_rostests})
    add_rostest(${_t})
  endforeach()
endif()
