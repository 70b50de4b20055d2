cmake_minimum_required(VERSION 3.0.2)
project(web_video_server)

find_package(catkin REQUIRED COMPONENTS rospy std_msgs sensor_msgs)
catkin_python_setup()

catkin_package()

# Every node script gets a devel/lib/web_video_server/ wrapper that runs the build's Python.
# The node is called web_video_server without .py, like the C++ reference, so launch files say
# pkg="web_video_server" type="web_video_server".
file(GLOB _node_scripts CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/*.py)
list(APPEND _node_scripts ${PROJECT_SOURCE_DIR}/scripts/web_video_server)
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
