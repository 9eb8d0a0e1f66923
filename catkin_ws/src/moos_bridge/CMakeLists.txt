cmake_minimum_required(VERSION 3.10)
project(moos_bridge)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs diagnostic_msgs marine_io nav_msgs nodelet pluginlib roscpp sensor_msgs std_msgs)
find_package(Threads REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS can_msgs diagnostic_msgs marine_io nav_msgs nodelet pluginlib roscpp
    sensor_msgs std_msgs
  DEPENDS GeographicLib
)

# ROS-free libraries get only include/ (no catkin include dirs), so a stray ROS include fails
# to compile here, on top of the layering check.
marine_io_core_library(${PROJECT_NAME}_protocol
  SOURCES src/protocol/moos_client.cpp src/protocol/moos_message.cpp
  LINK marine_io Threads::Threads)
marine_io_core_library(${PROJECT_NAME}_core
  SOURCES src/core/helm_gate.cpp src/core/mapping.cpp src/core/moos_grid.cpp
  LINK ${PROJECT_NAME}_protocol marine_io ${GeographicLib_LIBRARIES})

# ROS glue: conversions + bridge class, wrapped by the nodelet and the node. Target names are
# global in a catkin_make workspace: the node's is prefixed, and is also its rosrun name.
#catkin_lint: ignore_once literal_project_name
marine_io_ros_glue(NODE ${PROJECT_NAME}_node
  SOURCES src/ros/conversions.cpp src/ros/moos_bridge_ros.cpp LINK ${PROJECT_NAME}_core)

install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # moos_bridge.launch requires lat_origin and long_origin, which have no default by design.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

  catkin_add_gtest(${PROJECT_NAME}_test_protocol test/test_message.cpp test/test_client.cpp)
  target_link_libraries(${PROJECT_NAME}_test_protocol ${PROJECT_NAME}_protocol gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test_protocol PRIVATE
    MOOS_BRIDGE_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")

  catkin_add_gtest(${PROJECT_NAME}_test_core test/test_grid.cpp test/test_mapping.cpp
    test/test_helm_gate.cpp)
  target_link_libraries(${PROJECT_NAME}_test_core ${PROJECT_NAME}_core gtest_main)

  marine_io_ros_gtest(${PROJECT_NAME}_test_conversions test/test_conversions.cpp
    LINK ${PROJECT_NAME}_ros)

  # The parameter loader against a parameter server.
  marine_io_ros_gtest(${PROJECT_NAME}_test_params ROSTEST test/params.test test/test_params.cpp
    LINK ${PROJECT_NAME}_ros)

endif()
