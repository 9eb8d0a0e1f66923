cmake_minimum_required(VERSION 3.10)
project(moos_bridge)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs
  diagnostic_msgs
  marine_io
  nav_msgs
  nodelet
  pluginlib
  roscpp
  sensor_msgs
  std_msgs
)
find_package(Threads REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_core
  CATKIN_DEPENDS can_msgs diagnostic_msgs marine_io nav_msgs nodelet pluginlib roscpp
    sensor_msgs std_msgs
  DEPENDS GeographicLib
)

# ROS-free libraries get only include/ (no catkin include dirs), so a stray ROS include fails
# to compile here, on top of the layering check.
add_library(${PROJECT_NAME}_protocol src/protocol/moos_client.cpp src/protocol/moos_message.cpp)
target_include_directories(${PROJECT_NAME}_protocol PUBLIC include)
target_link_libraries(${PROJECT_NAME}_protocol marine_io Threads::Threads)

add_library(${PROJECT_NAME}_core src/core/helm_gate.cpp src/core/mapping.cpp
  src/core/moos_grid.cpp)
target_include_directories(${PROJECT_NAME}_core PUBLIC include)
target_link_libraries(${PROJECT_NAME}_core ${PROJECT_NAME}_protocol marine_io
  ${GeographicLib_LIBRARIES})
marine_io_ros_free(${PROJECT_NAME}_protocol ${PROJECT_NAME}_core)

# ROS glue: conversions + bridge class, wrapped by the nodelet and the node.
add_library(${PROJECT_NAME}_ros src/ros/conversions.cpp src/ros/moos_bridge_ros.cpp)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core marine_io_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet src/ros/nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_node src/ros/node.cpp)
set_target_properties(${PROJECT_NAME}_node PROPERTIES OUTPUT_NAME ${PROJECT_NAME}_node)
target_include_directories(${PROJECT_NAME}_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS
  ${PROJECT_NAME}_core
  ${PROJECT_NAME}_node
  ${PROJECT_NAME}_nodelet
  ${PROJECT_NAME}_protocol
  ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)

  catkin_add_gtest(${PROJECT_NAME}_test_protocol test/test_message.cpp test/test_client.cpp)
  target_link_libraries(${PROJECT_NAME}_test_protocol ${PROJECT_NAME}_protocol gtest_main)
  target_compile_definitions(${PROJECT_NAME}_test_protocol PRIVATE
    MOOS_BRIDGE_TEST_DATA="${PROJECT_SOURCE_DIR}/test/data")

  catkin_add_gtest(${PROJECT_NAME}_test_core test/test_grid.cpp test/test_mapping.cpp
    test/test_helm_gate.cpp)
  target_link_libraries(${PROJECT_NAME}_test_core ${PROJECT_NAME}_core gtest_main)

  catkin_add_gtest(${PROJECT_NAME}_test_conversions test/test_conversions.cpp)
  target_include_directories(${PROJECT_NAME}_test_conversions SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_conversions ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    gtest_main)

  # The parameter loader against a parameter server.
  add_rostest_gtest(${PROJECT_NAME}_test_params test/params.test test/test_params.cpp)
  target_include_directories(${PROJECT_NAME}_test_params SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_params ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

  # moos_bridge.launch requires lat_origin and long_origin, which have no default by design.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

endif()
