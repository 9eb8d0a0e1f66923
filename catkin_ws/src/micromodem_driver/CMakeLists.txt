cmake_minimum_required(VERSION 3.10)
project(micromodem_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs diagnostic_msgs marine_io nodelet pluginlib roscpp sensor_msgs std_msgs)
find_package(Threads REQUIRED)

# include/ is the core libraries' (marine_io_core_library), a function catkin_lint does not follow.
#catkin_lint: ignore unused_include_path
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_driver
  CATKIN_DEPENDS can_msgs diagnostic_msgs marine_io nodelet pluginlib roscpp sensor_msgs std_msgs
)

# ROS-free libraries get only include/ (no catkin include dirs), so a stray ROS include fails
# to compile here, on top of the CI grep.
marine_io_core_library(${PROJECT_NAME}_protocol
  SOURCES
    src/protocol/can_packet.cpp
    src/protocol/clock_sync.cpp
    src/protocol/decode.cpp
    src/protocol/modem_engine.cpp
    src/protocol/nmea.cpp
    src/protocol/owtt.cpp
    src/protocol/sentences.cpp
    src/protocol/tdma.cpp
    src/protocol/time_util.cpp
  LINK marine_io Threads::Threads)

# The ROS-free driver: transport, link, TDMA runner and clock threads around the engine.
marine_io_core_library(${PROJECT_NAME}_driver SOURCES src/driver/modem_driver.cpp
  LINK ${PROJECT_NAME}_protocol marine_io Threads::Threads)

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_decode_log src/tools/decode_log.cpp)
set_target_properties(${PROJECT_NAME}_decode_log PROPERTIES OUTPUT_NAME decode_log)
target_link_libraries(${PROJECT_NAME}_decode_log ${PROJECT_NAME}_protocol)
marine_io_ros_free(${PROJECT_NAME}_decode_log)

# ROS glue: conversions + ModemDriverRos, wrapped by the nodelet and the node.
marine_io_ros_glue(NODE micromodem_node
  SOURCES src/ros/conversions.cpp src/ros/modem_driver_ros.cpp LINK ${PROJECT_NAME}_driver)

install(TARGETS ${PROJECT_NAME}_decode_log RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  find_package(rostest REQUIRED)

  catkin_add_gtest(test_protocol
    test/test_can_packet.cpp
    test/test_clock_sync.cpp
    test/test_decode.cpp
    test/test_engine.cpp
    test/test_nmea.cpp
    test/test_owtt.cpp
    test/test_sentences.cpp
    test/test_tdma.cpp
    test/test_uplink.cpp
    test/test_time_util.cpp
  )
  target_link_libraries(test_protocol ${PROJECT_NAME}_protocol gtest_main)

  # The driver against a fake modem behind a pty, and replayed logs (threads, wall clock).
  catkin_add_gtest(test_modem_driver test/test_modem_driver.cpp)
  target_link_libraries(test_modem_driver ${PROJECT_NAME}_driver gtest_main)
  target_compile_definitions(test_modem_driver PRIVATE MM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  marine_io_ros_free(test_modem_driver)

  marine_io_ros_gtest(test_modem_conversions test/test_conversions.cpp LINK ${PROJECT_NAME}_ros)


  add_rostest_gtest(test_replay_nodelet test/replay_nodelet.test test/test_replay_nodelet.cpp)
  target_include_directories(test_replay_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_replay_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_replay_nodelet ${PROJECT_NAME}_nodelet)

  # The drivers against the modem simulator (ptys) and the pyacomms interop test, which parses
  # the simulator's output, are in can_sim.
endif()
