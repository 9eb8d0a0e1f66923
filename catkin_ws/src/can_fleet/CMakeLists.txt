cmake_minimum_required(VERSION 3.10)
project(can_fleet)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs diagnostic_msgs iver3_interface marine_io moos_bridge nav_msgs nodelet pluginlib
  roscpp sensor_msgs visualization_msgs)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

# include/ is the core library's (marine_io_core_library), a function catkin_lint does not follow.
#catkin_lint: ignore unused_include_path
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core
  CATKIN_DEPENDS can_msgs diagnostic_msgs iver3_interface marine_io moos_bridge nav_msgs nodelet
    pluginlib roscpp sensor_msgs visualization_msgs
  DEPENDS GeographicLib
)

# ROS-free core: the status packet codec, the vehicle's report builder, the ship's fleet
# tracker, the NODE_REPORT formatter and the map origin's geodesy.
marine_io_core_library(${PROJECT_NAME}_core
  SOURCES src/core/ellipse.cpp src/core/fleet_tracker.cpp src/core/node_report.cpp
    src/core/status_builder.cpp src/core/status_packet.cpp
  LINK marine_io ${GeographicLib_LIBRARIES})

# Glue: the status reporter's node and both nodelets; the topside's node below. Target names are
# global in a catkin_make workspace: the nodes' are prefixed (launch files name them).
#catkin_lint: ignore_once literal_project_name
marine_io_ros_glue(NODE ${PROJECT_NAME}_status_reporter
  SOURCES src/ros/conversions.cpp src/ros/status_reporter_ros.cpp src/ros/topside_ros.cpp
  LINK ${PROJECT_NAME}_core moos_bridge_core moos_bridge_protocol moos_bridge_ros)
#catkin_lint: ignore_once literal_project_name
add_executable(${PROJECT_NAME}_topside src/ros/topside_node.cpp)
target_include_directories(${PROJECT_NAME}_topside SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_topside ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_topside RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # status_reporter.launch requires vehicle_name and modem_id, which have no default by design.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

  catkin_add_gtest(${PROJECT_NAME}_test_core test/test_status_packet.cpp test/test_ellipse.cpp
    test/test_fleet_tracker.cpp test/test_node_report.cpp test/test_status_builder.cpp)
  target_link_libraries(${PROJECT_NAME}_test_core ${PROJECT_NAME}_core gtest_main)

  marine_io_ros_gtest(${PROJECT_NAME}_test_conversions test/test_conversions.cpp
    LINK ${PROJECT_NAME}_ros)

  # Both nodes against a fake uplink and fake vehicle topics.
  marine_io_ros_gtest(${PROJECT_NAME}_test_fleet ROSTEST test/fleet.test test/test_fleet.cpp
    LINK ${PROJECT_NAME}_core DEPENDS ${PROJECT_NAME}_topside ${PROJECT_NAME}_status_reporter)

  # The topside's NODE_REPORTs in a real MOOS-IvP community (MOOSDB, uFldNodeComms).
  # can_bringup's run_moos_ivp_test.py builds MOOS-IvP from ../shared/third_party once into the
  # top build tree (shared with can_bringup's moos_helm test), puts it on PATH, picks a free port
  # and runs test/topside_moos.test; without ../shared it is skipped, under CI=true it must run.
  add_executable(${PROJECT_NAME}_test_topside_moos EXCLUDE_FROM_ALL test/test_topside_moos.cpp)
  target_include_directories(${PROJECT_NAME}_test_topside_moos SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS} ${GTEST_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_topside_moos ${PROJECT_NAME}_core
    moos_bridge_protocol ${catkin_LIBRARIES} ${GTEST_LIBRARIES})
  add_dependencies(tests ${PROJECT_NAME}_test_topside_moos)
  get_filename_component(_repo_root "${PROJECT_SOURCE_DIR}/../../.." ABSOLUTE)
  catkin_run_tests_target(moos_ivp topside moos-ivp-topside-setup.xml
    COMMAND "${PYTHON_EXECUTABLE} \
${PROJECT_SOURCE_DIR}/../can_bringup/test/moos_ivp/run_moos_ivp_test.py \
--repo-root ${_repo_root} --build-dir ${CMAKE_BINARY_DIR}/moos_ivp \
--results-dir ${CATKIN_TEST_RESULTS_DIR} \
--junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/moos-ivp-topside-setup.xml \
--rostest ${PROJECT_NAME} topside_moos.test"
    DEPENDENCIES ${PROJECT_NAME}_test_topside_moos ${PROJECT_NAME}_topside)
endif()
