cmake_minimum_required(VERSION 3.10)
project(iver3_interface)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_msgs can_nav diagnostic_msgs message_generation nav_msgs nodelet pluginlib roscpp roslib
  sensor_msgs std_msgs)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

add_message_files(FILES FrontseatStatus.msg HelmCommand.msg RawSentence.msg)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_can_nav_model
  CATKIN_DEPENDS can_msgs can_nav diagnostic_msgs message_runtime nav_msgs nodelet pluginlib roscpp
                 roslib sensor_msgs std_msgs
  DEPENDS YAML_CPP
)

include_directories(include ${catkin_INCLUDE_DIRS})

# ROS-free core: protocol (framing, sentences, helm safety, link state, UVC log, JSON),
# conversions, transports, driver thread and the frontseat simulator.
add_library(${PROJECT_NAME}_core
  src/conversions.cpp
  src/driver/frontseat_driver.cpp
  src/driver/transport.cpp
  src/protocol/frontseat_link.cpp
  src/protocol/helm_safety.cpp
  src/protocol/json.cpp
  src/protocol/messages.cpp
  src/protocol/sentence.cpp
  src/protocol/uvc_log.cpp
  src/sim/frontseat_sim.cpp
  src/sim/pty_server.cpp
)
target_include_directories(${PROJECT_NAME}_core SYSTEM PUBLIC ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core ${YAML_CPP_LIBRARIES} Threads::Threads)

# The simulator's vehicle: can_nav's dynamic model. A library of its own so that the driver
# (core, ros, nodelet) does not link can_nav and Ceres. sim_setup builds the simulator for both
# simulator executables.
add_library(${PROJECT_NAME}_can_nav_model src/sim/can_nav_vehicle_model.cpp src/sim/sim_setup.cpp)
target_link_libraries(${PROJECT_NAME}_can_nav_model ${PROJECT_NAME}_core ${can_nav_LIBRARIES})

# ROS glue shared by the nodelet and the node.
add_library(${PROJECT_NAME}_ros src/ros/iver3_driver_ros.cpp)
add_dependencies(${PROJECT_NAME}_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${catkin_LIBRARIES})

add_library(${PROJECT_NAME}_nodelet src/ros/nodelet.cpp)
target_link_libraries(${PROJECT_NAME}_nodelet ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

add_executable(iver3_driver_node src/ros/node.cpp)
target_link_libraries(iver3_driver_node ${PROJECT_NAME}_ros ${catkin_LIBRARIES})

# Target names are global in a catkin_make workspace: prefix them, keep the rosrun name.
add_executable(${PROJECT_NAME}_decode_log src/tools/decode_log.cpp)
set_target_properties(${PROJECT_NAME}_decode_log PROPERTIES OUTPUT_NAME decode_log)
target_link_libraries(${PROJECT_NAME}_decode_log ${PROJECT_NAME}_core)

add_executable(frontseat_sim src/tools/frontseat_sim_main.cpp)
target_link_libraries(frontseat_sim ${PROJECT_NAME}_can_nav_model ${catkin_LIBRARIES})
# The same simulator plus the true state on ROS topics (sim/vehicle/truth, sim/modem_<id>/fix).
add_executable(frontseat_sim_node src/ros/frontseat_sim_node.cpp)
target_link_libraries(frontseat_sim_node ${PROJECT_NAME}_can_nav_model ${catkin_LIBRARIES})

install(TARGETS ${PROJECT_NAME}_can_nav_model ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelet
  ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS frontseat_sim frontseat_sim_node iver3_driver_node ${PROJECT_NAME}_decode_log
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  foreach(t conversions helm pty_sim sentence sim uvc_log)
    catkin_add_gtest(test_${t} test/test_${t}.cpp test/gtest_main.cpp)
    target_link_libraries(test_${t} ${PROJECT_NAME}_core)
    if(t STREQUAL "pty_sim" OR t STREQUAL "sim")
      target_link_libraries(test_${t} ${PROJECT_NAME}_can_nav_model)
    endif()
    target_compile_definitions(test_${t} PRIVATE
      TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
      CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  endforeach()

  catkin_add_gtest(test_decode_log test/test_decode_log.cpp test/gtest_main.cpp)
  target_link_libraries(test_decode_log ${PROJECT_NAME}_core)
  add_dependencies(test_decode_log ${PROJECT_NAME}_decode_log)
  target_compile_definitions(test_decode_log PRIVATE
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    DECODE_LOG_BIN="$<TARGET_FILE:${PROJECT_NAME}_decode_log>")

  catkin_add_gtest(${PROJECT_NAME}_test_can_nav_model test/test_can_nav_model.cpp
    test/gtest_main.cpp)
  target_link_libraries(${PROJECT_NAME}_test_can_nav_model ${PROJECT_NAME}_can_nav_model
    ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_test_can_nav_model frontseat_sim)
  target_compile_definitions(${PROJECT_NAME}_test_can_nav_model PRIVATE
    FRONTSEAT_SIM_BIN="$<TARGET_FILE:frontseat_sim>"
    CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")

  add_rostest_gtest(test_nodelet_interface test/nodelet_interface.test
    test/test_nodelet_interface.cpp)
  target_link_libraries(test_nodelet_interface ${catkin_LIBRARIES})
  add_dependencies(test_nodelet_interface ${PROJECT_NAME}_nodelet frontseat_sim
    iver3_driver_node ${${PROJECT_NAME}_EXPORTED_TARGETS})
  add_rostest_gtest(test_glue test/glue.test test/test_glue.cpp)
  target_link_libraries(test_glue ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  target_compile_definitions(test_glue PRIVATE
    TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  add_rostest(test/sim_launch_nodelet.test DEPENDENCIES test_nodelet_interface)
  add_rostest(test/sim_launch_node.test DEPENDENCIES test_nodelet_interface)
endif()
