cmake_minimum_required(VERSION 3.10)
project(can_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS
  can_nav iver3_interface marine_io micromodem_driver nav_msgs roscpp roslib sensor_msgs)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)

# include/ is the core libraries' (marine_io_core_library), a function catkin_lint does not follow.
#catkin_lint: ignore unused_include_path
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_frontseat ${PROJECT_NAME}_modem ${PROJECT_NAME}_ship
  CATKIN_DEPENDS can_nav iver3_interface marine_io micromodem_driver nav_msgs roscpp roslib
                 sensor_msgs
  DEPENDS YAML_CPP
)

# The cores (src/core) and src/tools are ROS-free: they get only include/ and the ROS-free
# libraries of the packages they simulate (targets, not catkin_INCLUDE_DIRS / catkin_LIBRARIES),
# so a stray ROS include fails to compile, on top of scripts/lint.sh layering. Everything that
# includes ROS is in src/ros/.

# The Iver3 frontseat (UVC side of Remote Helm) flying can_nav's dynamic model, on a pty.
marine_io_core_library(${PROJECT_NAME}_frontseat
  SOURCES
    src/core/can_nav_vehicle_model.cpp
    src/core/frontseat_pty_server.cpp
    src/core/frontseat_sim.cpp
    src/core/frontseat_sim_setup.cpp
  LINK iver3_interface_core marine_io can_nav_core can_nav_config ${YAML_CPP_LIBRARIES}
    Threads::Threads)
target_include_directories(${PROJECT_NAME}_frontseat SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})

# The Micro-Modems and the acoustic channel between them (no I/O: the node puts them on ptys).
marine_io_core_library(${PROJECT_NAME}_modem SOURCES src/core/modem_sim.cpp
  LINK micromodem_driver_protocol)

# The ship's track and GPS (can_nav's geodetic frame).
marine_io_core_library(${PROJECT_NAME}_ship SOURCES src/core/ship_track.cpp LINK can_nav_core)

# Executables keep their rosrun names (target names are global in a catkin_make workspace).
# The ROS ones see the catkin include dirs, privately.
add_executable(frontseat_sim src/ros/frontseat_sim_main.cpp)
target_include_directories(frontseat_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(frontseat_sim ${PROJECT_NAME}_frontseat ${catkin_LIBRARIES})

add_executable(frontseat_sim_node src/ros/frontseat_sim_node.cpp)
target_include_directories(frontseat_sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(frontseat_sim_node ${PROJECT_NAME}_frontseat ${catkin_LIBRARIES})
add_dependencies(frontseat_sim_node ${catkin_EXPORTED_TARGETS})

add_executable(modem_sim src/ros/modem_sim_node.cpp)
target_include_directories(modem_sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(modem_sim ${PROJECT_NAME}_modem ${catkin_LIBRARIES})
add_dependencies(modem_sim ${catkin_EXPORTED_TARGETS})

add_executable(sim_emit src/tools/sim_emit.cpp)
target_link_libraries(sim_emit ${PROJECT_NAME}_modem)
marine_io_ros_free(sim_emit)

add_executable(ship_sim_node src/ros/ship_sim_node.cpp)
target_include_directories(ship_sim_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(ship_sim_node ${PROJECT_NAME}_ship ${catkin_LIBRARIES})
add_dependencies(ship_sim_node ${catkin_EXPORTED_TARGETS})

install(TARGETS frontseat_sim frontseat_sim_node modem_sim ship_sim_node sim_emit
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)

  # Simulator cores.
  catkin_add_gtest(${PROJECT_NAME}_test_frontseat_sim test/test_frontseat_sim.cpp)
  target_link_libraries(${PROJECT_NAME}_test_frontseat_sim ${PROJECT_NAME}_frontseat gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_test_modem_sim test/test_modem_sim.cpp)
  target_link_libraries(${PROJECT_NAME}_test_modem_sim ${PROJECT_NAME}_modem gtest_main)
  catkin_add_gtest(${PROJECT_NAME}_test_ship_track test/test_ship_track.cpp)
  target_link_libraries(${PROJECT_NAME}_test_ship_track ${PROJECT_NAME}_ship)

  # The frontseat's vehicle is can_nav's model: flown, checked, and run as the executable.
  marine_io_ros_gtest(${PROJECT_NAME}_test_can_nav_model test/test_can_nav_model.cpp
    LINK ${PROJECT_NAME}_frontseat DEPENDS frontseat_sim)
  target_compile_definitions(${PROJECT_NAME}_test_can_nav_model PRIVATE
    FRONTSEAT_SIM_BIN="$<TARGET_FILE:frontseat_sim>"
    CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
    IVER3_CONFIG_DIR="${iver3_interface_SOURCE_PREFIX}/config")

  # The Iver3 driver thread against the frontseat simulator over a real pty.
  catkin_add_gtest(${PROJECT_NAME}_test_frontseat_pty test/test_frontseat_pty.cpp)
  target_link_libraries(${PROJECT_NAME}_test_frontseat_pty ${PROJECT_NAME}_frontseat gtest_main)

  # The Iver3 driver's ROS interface against the simulator: nodelet in a manager, and the real
  # launch file as node and as nodelet.
  marine_io_ros_gtest(${PROJECT_NAME}_test_iver3_interface ROSTEST test/iver3_nodelet_interface.test
    test/test_iver3_interface.cpp DEPENDS frontseat_sim iver3_interface_nodelet iver3_driver_node)
  add_rostest(test/iver3_sim_launch_nodelet.test DEPENDENCIES ${PROJECT_NAME}_test_iver3_interface)
  add_rostest(test/iver3_sim_launch_node.test DEPENDENCIES ${PROJECT_NAME}_test_iver3_interface)

  # Both Micro-Modem drivers (ship node, vehicle nodelet) against the modem simulator.
  marine_io_ros_gtest(${PROJECT_NAME}_test_modem_e2e_pty ROSTEST test/modem_e2e_pty.test
    test/test_modem_e2e_pty.cpp DEPENDS micromodem_driver_nodelet micromodem_node modem_sim)

  # Interop with WHOI pyacomms (PyPI acomms 3.1.1) in a virtualenv kept in the build tree: the
  # simulated modems' sentences, parsed by pyacomms and by micromodem_driver's decode_log.
  set(_interop_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pyacomms-interop.xml)
  catkin_run_tests_target(pyacomms interop pyacomms-interop.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/interop/pyacomms_interop.py \
--venv ${CMAKE_CURRENT_BINARY_DIR}/pyacomms_venv --sim-emit $<TARGET_FILE:sim_emit> \
--decode-log $<TARGET_FILE:micromodem_driver_decode_log> --junit ${_interop_xml}"
    DEPENDENCIES micromodem_driver_decode_log sim_emit)
endif()
