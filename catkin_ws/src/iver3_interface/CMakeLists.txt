cmake_minimum_required(VERSION 3.10)
project(iver3_interface)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs diagnostic_msgs marine_io message_generation nav_msgs nodelet pluginlib roscpp
  sensor_msgs std_msgs)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

add_message_files(FILES FrontseatStatus.msg)
generate_messages(DEPENDENCIES std_msgs)

# include/ is the core libraries' (marine_io_core_library), a function catkin_lint does not follow.
#catkin_lint: ignore unused_include_path
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros
  CATKIN_DEPENDS can_msgs diagnostic_msgs marine_io message_runtime nav_msgs nodelet pluginlib
                 roscpp sensor_msgs std_msgs
  DEPENDS YAML_CPP
)

# generate_messages() puts the devel space's include dir (generated message headers) on the
# whole directory, hence on every target: take it off, so that the ROS-free targets below get
# only what they ask for. The ROS targets get it back with the catkin include dirs.
set_directory_properties(PROPERTIES INCLUDE_DIRECTORIES "")

# ROS-free core: protocol (sentences, helm safety, link state, UVC log, JSON), unit/frame/
# calibration conversions and the driver thread. Framing, transports and the line link are
# marine_io's. It gets only include/ and yaml-cpp (no catkin include dirs), so a stray ROS
# include fails to compile here, on top of scripts/lint.sh layering.
marine_io_core_library(${PROJECT_NAME}_core
  SOURCES
    src/core/conversions.cpp
    src/driver/frontseat_driver.cpp
    src/protocol/frontseat_link.cpp
    src/protocol/helm_safety.cpp
    src/protocol/json.cpp
    src/protocol/messages.cpp
    src/protocol/uvc_log.cpp
  LINK marine_io ${YAML_CPP_LIBRARIES} Threads::Threads)
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC ${YAML_CPP_INCLUDE_DIR})

# ROS glue shared by the nodelet and the node: message conversions and Iver3DriverRos.
marine_io_ros_glue(NODE iver3_driver_node
  SOURCES src/ros/conversions.cpp src/ros/iver3_driver_ros.cpp LINK ${PROJECT_NAME}_core)

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_decode_log src/tools/decode_log.cpp)
set_target_properties(${PROJECT_NAME}_decode_log PROPERTIES OUTPUT_NAME decode_log)
target_link_libraries(${PROJECT_NAME}_decode_log ${PROJECT_NAME}_core)
marine_io_ros_free(${PROJECT_NAME}_decode_log)

install(TARGETS ${PROJECT_NAME}_decode_log RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  # ROS-free tests link the core only.
  foreach(t conversions driver_replay helm sentence uvc_log)
    catkin_add_gtest(test_${t} test/test_${t}.cpp)
    target_link_libraries(test_${t} ${PROJECT_NAME}_core gtest_main)
    target_compile_definitions(test_${t} PRIVATE
      TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()

  # The ROS message conversions (no roscore needed).
  marine_io_ros_gtest(test_ros_conversions test/test_ros_conversions.cpp LINK ${PROJECT_NAME}_ros)
  target_compile_definitions(test_ros_conversions PRIVATE CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

  catkin_add_gtest(test_decode_log test/test_decode_log.cpp)
  target_link_libraries(test_decode_log ${PROJECT_NAME}_core gtest_main)
  add_dependencies(test_decode_log ${PROJECT_NAME}_decode_log)
  target_compile_definitions(test_decode_log PRIVATE
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    DECODE_LOG_BIN="$<TARGET_FILE:${PROJECT_NAME}_decode_log>")

  # The glue in-process: parameters and a replay through the publishing path. The driver
  # against the frontseat simulator (pty, nodelet, launch file) is tested in can_sim.
  add_rostest_gtest(test_glue test/glue.test test/test_glue.cpp)
  target_include_directories(test_glue SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_glue ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  target_compile_definitions(test_glue PRIVATE
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
endif()
