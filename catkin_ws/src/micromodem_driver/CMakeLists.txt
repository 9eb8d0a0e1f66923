cmake_minimum_required(VERSION 3.10)
project(micromodem_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs
  diagnostic_msgs
  marine_io
  nodelet
  pluginlib
  roscpp
  sensor_msgs
  std_msgs
)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_driver
  CATKIN_DEPENDS can_msgs diagnostic_msgs marine_io nodelet pluginlib roscpp sensor_msgs std_msgs
)

# ROS-free libraries get only include/ (no catkin include dirs), so a stray ROS include fails
# to compile here, on top of the CI grep.
add_library(${PROJECT_NAME}_protocol
  src/protocol/can_packet.cpp
  src/protocol/clock_sync.cpp
  src/protocol/decode.cpp
  src/protocol/modem_engine.cpp
  src/protocol/nmea.cpp
  src/protocol/owtt.cpp
  src/protocol/sentences.cpp
  src/protocol/tdma.cpp
  src/protocol/time_util.cpp
)
target_include_directories(${PROJECT_NAME}_protocol PUBLIC include)
# marine_io's ROS-free library only (its include dir carries no ROS headers).
target_link_libraries(${PROJECT_NAME}_protocol marine_io Threads::Threads)
marine_io_ros_free(${PROJECT_NAME}_protocol)

# The ROS-free driver: transport, link, TDMA runner and clock threads around the engine.
add_library(${PROJECT_NAME}_driver src/driver/modem_driver.cpp)
target_include_directories(${PROJECT_NAME}_driver PUBLIC include)
target_link_libraries(${PROJECT_NAME}_driver ${PROJECT_NAME}_protocol marine_io Threads::Threads)
marine_io_ros_free(${PROJECT_NAME}_driver)

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_decode_log src/tools/decode_log.cpp)
set_target_properties(${PROJECT_NAME}_decode_log PROPERTIES OUTPUT_NAME decode_log)
target_link_libraries(${PROJECT_NAME}_decode_log ${PROJECT_NAME}_protocol)
marine_io_ros_free(${PROJECT_NAME}_decode_log)

# ROS glue: conversions + ModemDriverRos, wrapped by the nodelet and the node.
add_library(${PROJECT_NAME}_ros src/ros/conversions.cpp src/ros/modem_driver_ros.cpp)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_driver marine_io_ros ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet src/ros/nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(micromodem_node src/ros/node.cpp)
target_include_directories(micromodem_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(micromodem_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

install(TARGETS
  ${PROJECT_NAME}_decode_log
  ${PROJECT_NAME}_driver
  ${PROJECT_NAME}_nodelet
  ${PROJECT_NAME}_protocol
  ${PROJECT_NAME}_ros
  micromodem_node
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

  catkin_add_gtest(test_protocol
    test/test_can_packet.cpp
    test/test_clock_sync.cpp
    test/test_decode.cpp
    test/test_engine.cpp
    test/test_nmea.cpp
    test/test_owtt.cpp
    test/test_sentences.cpp
    test/test_tdma.cpp
    test/test_time_util.cpp
  )
  target_link_libraries(test_protocol ${PROJECT_NAME}_protocol gtest_main)

  # The driver against a fake modem behind a pty, and replayed logs (threads, wall clock).
  catkin_add_gtest(test_modem_driver test/test_modem_driver.cpp)
  target_link_libraries(test_modem_driver ${PROJECT_NAME}_driver gtest_main)
  target_compile_definitions(test_modem_driver PRIVATE MM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data")
  marine_io_ros_free(test_modem_driver)

  catkin_add_gtest(test_modem_conversions test/test_conversions.cpp)
  target_include_directories(test_modem_conversions SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_modem_conversions ${PROJECT_NAME}_ros ${catkin_LIBRARIES} gtest_main)

  roslaunch_add_file_check(launch)

  add_rostest_gtest(test_replay_nodelet test/replay_nodelet.test test/test_replay_nodelet.cpp)
  target_include_directories(test_replay_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_replay_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_replay_nodelet ${PROJECT_NAME}_nodelet)

  # The drivers against the modem simulator (ptys) and the pyacomms interop test, which parses
  # the simulator's output, are in can_sim.
endif()
