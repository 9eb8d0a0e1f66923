cmake_minimum_required(VERSION 3.10)
project(micromodem_driver)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs
  diagnostic_msgs
  nodelet
  pluginlib
  roscpp
  sensor_msgs
  std_msgs
)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_protocol ${PROJECT_NAME}_sim ${PROJECT_NAME}_transport
  CATKIN_DEPENDS can_msgs diagnostic_msgs nodelet pluginlib roscpp sensor_msgs std_msgs
)

# ROS-free libraries get only include/ (no catkin include dirs), so a stray ROS include fails
# to compile here, on top of the CI grep.
add_library(${PROJECT_NAME}_protocol
  src/protocol/can_packet.cpp
  src/protocol/decode.cpp
  src/protocol/modem_engine.cpp
  src/protocol/nmea.cpp
  src/protocol/owtt.cpp
  src/protocol/sentences.cpp
  src/protocol/tdma.cpp
  src/protocol/time_util.cpp
)
target_include_directories(${PROJECT_NAME}_protocol PUBLIC include)
target_link_libraries(${PROJECT_NAME}_protocol Threads::Threads)

add_library(${PROJECT_NAME}_transport src/transport/line_transport.cpp)
target_link_libraries(${PROJECT_NAME}_transport ${PROJECT_NAME}_protocol)

add_library(${PROJECT_NAME}_sim src/sim/sim_core.cpp)
target_link_libraries(${PROJECT_NAME}_sim ${PROJECT_NAME}_protocol)

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_decode_log src/nodes/decode_log.cpp)
set_target_properties(${PROJECT_NAME}_decode_log PROPERTIES OUTPUT_NAME decode_log)
target_link_libraries(${PROJECT_NAME}_decode_log ${PROJECT_NAME}_protocol)

add_executable(sim_emit src/sim/sim_emit.cpp)
target_link_libraries(sim_emit ${PROJECT_NAME}_sim)

# ROS glue: conversions + driver class, wrapped by the nodelet and the node.
add_library(${PROJECT_NAME}_ros src/conversions.cpp src/modem_driver.cpp)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_transport ${PROJECT_NAME}_protocol
  ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

add_library(${PROJECT_NAME}_nodelet src/modem_nodelet.cpp)
target_include_directories(${PROJECT_NAME}_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(micromodem_node src/nodes/micromodem_node.cpp)
target_include_directories(micromodem_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(micromodem_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(modem_sim src/sim/modem_sim_node.cpp)
target_include_directories(modem_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(modem_sim ${PROJECT_NAME}_sim ${catkin_LIBRARIES})
add_dependencies(modem_sim ${catkin_EXPORTED_TARGETS})

install(TARGETS
  ${PROJECT_NAME}_decode_log
  ${PROJECT_NAME}_nodelet
  ${PROJECT_NAME}_protocol
  ${PROJECT_NAME}_ros
  ${PROJECT_NAME}_sim
  ${PROJECT_NAME}_transport
  micromodem_node
  modem_sim
  sim_emit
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
    test/gtest_main.cpp
    test/test_can_packet.cpp
    test/test_decode.cpp
    test/test_engine.cpp
    test/test_nmea.cpp
    test/test_owtt.cpp
    test/test_sentences.cpp
    test/test_sim.cpp
    test/test_tdma.cpp
    test/test_time_util.cpp
  )
  target_link_libraries(test_protocol ${PROJECT_NAME}_protocol ${PROJECT_NAME}_sim)

  catkin_add_gtest(test_transport test/gtest_main.cpp test/test_transport.cpp)
  target_link_libraries(test_transport ${PROJECT_NAME}_transport)

  catkin_add_gtest(test_modem_conversions test/gtest_main.cpp test/test_conversions.cpp)
  target_include_directories(test_modem_conversions SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_modem_conversions ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

  roslaunch_add_file_check(launch)

  add_rostest_gtest(test_replay_nodelet test/replay_nodelet.test test/test_replay_nodelet.cpp)
  target_include_directories(test_replay_nodelet SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_replay_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  add_dependencies(test_replay_nodelet ${PROJECT_NAME}_nodelet)

  add_rostest_gtest(test_e2e_pty test/e2e_pty.test test/test_e2e_pty.cpp)
  target_include_directories(test_e2e_pty SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_e2e_pty ${catkin_LIBRARIES})
  add_dependencies(test_e2e_pty ${PROJECT_NAME}_nodelet micromodem_node modem_sim)

  # Interop with WHOI pyacomms (PyPI acomms 3.1.1) in a virtualenv kept in the build tree.
  set(_interop_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyacomms-interop.xml)
  catkin_run_tests_target(pyacomms interop pyacomms-interop.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/interop/pyacomms_interop.py \
--venv ${CMAKE_CURRENT_BINARY_DIR}/pyacomms_venv --sim-emit $<TARGET_FILE:sim_emit> \
--decode-log $<TARGET_FILE:${PROJECT_NAME}_decode_log> --junit ${_interop_xml}"
    DEPENDENCIES ${PROJECT_NAME}_decode_log sim_emit)
endif()
