cmake_minimum_required(VERSION 3.10)
project(can_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs diagnostic_msgs geometry_msgs marine_io nav_msgs nodelet pluginlib roscpp sensor_msgs
  tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_config ${PROJECT_NAME}_ros
  CATKIN_DEPENDS can_msgs diagnostic_msgs geometry_msgs marine_io nav_msgs nodelet pluginlib roscpp
    sensor_msgs tf2_ros visualization_msgs
  DEPENDS CERES EIGEN3 GeographicLib YAML_CPP
)

# The ROS-free estimator core: standard library, Eigen, Ceres (Jets), GeographicLib only.
add_library(${PROJECT_NAME}_core
  src/core/latency_window.cpp
  src/core/navigator.cpp
  src/core/navigator_bank.cpp
  src/core/navigator_clones.cpp
  src/core/navigator_predict.cpp
  src/core/navigator_update.cpp
  src/core/observations.cpp
  src/core/params.cpp
  src/core/process_model.cpp
  src/core/rts_recorder.cpp
  src/core/ship_manoeuvre.cpp
  src/core/vehicle_model.cpp
  src/core/viz_geometry.cpp
)
# GeographicLib's headers live in /usr/include, already on every path.
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core PUBLIC marine_io Ceres::ceres ${GeographicLib_LIBRARIES}
  Threads::Threads)
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# YAML files of the estimator (model and parameters); ROS-free as well.
add_library(${PROJECT_NAME}_config src/config/config_io.cpp)
target_link_libraries(${PROJECT_NAME}_config PUBLIC ${PROJECT_NAME}_core yaml-cpp)
target_compile_options(${PROJECT_NAME}_config PRIVATE -Wall -Wextra)
# A ROS header in either ROS-free library fails to compile (marine_io's CMake extras), on top of
# scripts/lint.sh layering.
marine_io_ros_free(${PROJECT_NAME}_core ${PROJECT_NAME}_config)

# ROS glue: conversions + CanNavRos, wrapped by the nodelet and the node. Only these targets see
# the catkin include dirs; the two libraries above stay ROS-free.
add_library(${PROJECT_NAME}_ros
  src/ros/can_nav_ros.cpp
  src/ros/conversions.cpp
  src/ros/nav_diagnostics.cpp
  src/ros/nav_markers.cpp
  src/ros/nav_params.cpp
)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_config ${PROJECT_NAME}_core
  ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_ros PRIVATE -Wall -Wextra)
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet src/ros/nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_nodelet PRIVATE -Wall -Wextra)

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_node_exe src/ros/node.cpp)
set_target_properties(${PROJECT_NAME}_node_exe PROPERTIES OUTPUT_NAME ${PROJECT_NAME}_node)
target_include_directories(${PROJECT_NAME}_node_exe SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_node_exe ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_node_exe PRIVATE -Wall -Wextra)

install(TARGETS ${PROJECT_NAME}_config ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(TARGETS ${PROJECT_NAME}_node_exe RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(PROGRAMS scripts/bench_common.sh scripts/measure_realtime.sh DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_core
    test/test_geometry.cpp
    test/test_vehicle_model.cpp
    test/test_process_model.cpp
    test/test_observations.cpp
    test/test_navigator.cpp
    test/test_navigator_bank.cpp
    test/test_ship_manoeuvre.cpp
    test/test_config_io.cpp
    test/test_viz_geometry.cpp
    test/test_rts_recorder.cpp
  )
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core ${PROJECT_NAME}_config
    gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_core PRIVATE
    CAN_NAV_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  roslaunch_add_file_check(launch)

  catkin_add_gtest(${PROJECT_NAME}_test_conversions test/ros/test_conversions.cpp)
  target_include_directories(${PROJECT_NAME}_test_conversions SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_conversions ${PROJECT_NAME}_ros ${catkin_LIBRARIES}
    gtest_main)

  # One gtest binary, run against the real launch file as a nodelet and as a node.
  add_rostest_gtest(${PROJECT_NAME}_test_nav_nodelet test/ros/nav_nodelet.test
    test/ros/test_nav_nodelet.cpp)
  add_rostest(test/ros/nav_node.test DEPENDENCIES ${PROJECT_NAME}_test_nav_nodelet
    ${PROJECT_NAME}_node_exe)
  target_include_directories(${PROJECT_NAME}_test_nav_nodelet SYSTEM PRIVATE
    ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_nav_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_test_nav_nodelet ${PROJECT_NAME}_nodelet)
endif()
