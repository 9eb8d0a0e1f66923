cmake_minimum_required(VERSION 3.10)
project(marine_io)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS can_msgs diagnostic_msgs roscpp)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME} ${PROJECT_NAME}_ros
  CATKIN_DEPENDS can_msgs diagnostic_msgs roscpp
  CFG_EXTRAS ${PROJECT_NAME}-extras.cmake
)
include(cmake/${PROJECT_NAME}-extras.cmake)

# ROS-free: only include/ (no catkin include dirs), so a stray ROS include fails to compile here,
# on top of the layering check (scripts/lint.sh layering).
add_library(${PROJECT_NAME}
  src/civil_time.cpp
  src/fields.cpp
  src/json_writer.cpp
  src/line_framer.cpp
  src/line_link.cpp
  src/log_line.cpp
  src/nmea.cpp
  src/pty.cpp
  src/replay.cpp
  src/serial_port.cpp
  src/sound_speed.cpp
  src/tcp_transport.cpp
  src/transport.cpp
  src/transport_factory.cpp
)
target_include_directories(${PROJECT_NAME} PUBLIC include)
target_link_libraries(${PROJECT_NAME} Threads::Threads)
marine_io_ros_free(${PROJECT_NAME})

# The ROS glue helpers: parameters, time, diagnostics and the raw-sentence topic.
add_library(${PROJECT_NAME}_ros
  src/ros/diagnostics.cpp
  src/ros/params.cpp
  src/ros/raw_sentence.cpp
  src/ros/time.cpp
)
target_include_directories(${PROJECT_NAME}_ros PUBLIC include)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME} ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

install(TARGETS ${PROJECT_NAME} ${PROJECT_NAME}_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(${PROJECT_NAME}_test
    test/test_civil_time.cpp
    test/test_fields.cpp
    test/test_heading.cpp
    test/test_json.cpp
    test/test_line_framer.cpp
    test/test_log_line.cpp
    test/test_nmea.cpp
    test/test_sound_speed.cpp
  )
  target_link_libraries(${PROJECT_NAME}_test ${PROJECT_NAME} gtest_main)

  # Transports against a pty and log files (real threads, wall clock).
  catkin_add_gtest(${PROJECT_NAME}_test_transport test/test_transport.cpp test/test_transport_factory.cpp)
  target_link_libraries(${PROJECT_NAME}_test_transport ${PROJECT_NAME} gtest_main)

  # The time and diagnostics helpers (no roscore: ros::Time and messages only).
  catkin_add_gtest(${PROJECT_NAME}_test_ros_helpers test/test_ros_helpers.cpp)
  target_include_directories(${PROJECT_NAME}_test_ros_helpers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_ros_helpers ${PROJECT_NAME}_ros gtest_main)

  # The ROS parameter helpers (renamed keys) against a parameter server.
  find_package(rostest REQUIRED)
  add_rostest_gtest(${PROJECT_NAME}_test_params test/params.test test/test_params.cpp)
  target_include_directories(${PROJECT_NAME}_test_params SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_params ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
endif()
