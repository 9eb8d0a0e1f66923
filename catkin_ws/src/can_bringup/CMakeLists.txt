cmake_minimum_required(VERSION 3.10)
project(can_bringup)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS can_msgs can_nav can_tools nav_msgs roscpp sensor_msgs)

catkin_package(CATKIN_DEPENDS can_msgs can_nav can_tools nav_msgs roscpp sensor_msgs)

# The simulators sim.launch runs (frontseat, modems, ship) are can_sim's.
install(PROGRAMS scripts/play_bag DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/fleet_resources.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(roslaunch REQUIRED)
  find_package(rostest REQUIRED)
  # replay.launch requires bag:=, which has no default by design.
  roslaunch_add_file_check(launch IGNORE_UNSET_ARGS)

  # Bag regression: import lawnmower_a, play it through replay.launch, compare with can_tools'
  # offline evaluator on the same dive.
  add_rostest_gtest(${PROJECT_NAME}_test_replay test/replay_regression.test
    test/test_replay_regression.cpp)
  target_include_directories(${PROJECT_NAME}_test_replay SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_replay ${catkin_LIBRARIES})
  target_compile_definitions(${PROJECT_NAME}_test_replay PRIVATE
    CAN_BRINGUP_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/test_data"
    CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")

  # Whole simulated mission (sim.launch) against the simulator's truth.
  add_rostest_gtest(${PROJECT_NAME}_test_sim_system test/sim_system.test
    test/test_sim_system.cpp)
  target_include_directories(${PROJECT_NAME}_test_sim_system SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_sim_system ${catkin_LIBRARIES})
  add_dependencies(${PROJECT_NAME}_test_sim_system frontseat_sim_node modem_sim ship_sim_node)

  # fleet_sim.launch with 3 vehicles against each vehicle's truth (a python checker).
  add_rostest(test/fleet_system.test DEPENDENCIES frontseat_sim_node modem_sim ship_sim_node)

  # sim.launch with the MOOS bridge against a real MOOSDB, built from the repository root's
  # ../shared/third_party into the build tree, and pymoos2 (PyPI) in a build-tree virtualenv.
  # Without ../shared it is skipped with a message; under CI=true it must run.
  catkin_install_python(PROGRAMS test/moos/test_moos_system.py
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  get_filename_component(_repo_root "${PROJECT_SOURCE_DIR}/../../.." ABSOLUTE)
  catkin_run_tests_target(moos system moos-system-setup.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/moos/run_moos_system.py \
--repo-root ${_repo_root} --build-dir ${CMAKE_CURRENT_BINARY_DIR}/moos_system \
--results-dir ${CATKIN_TEST_RESULTS_DIR} \
--junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/moos-system-setup.xml"
    DEPENDENCIES frontseat_sim_node modem_sim ship_sim_node)

  # A real MOOS-IvP helm (pHelmIvP) drives sim.launch's vehicle through the MOOS bridge.
  # run_moos_ivp_test.py builds MOOS-IvP from ../shared/third_party once into the top build
  # tree (${CMAKE_BINARY_DIR}/moos_ivp, shared with any other package's MOOS-IvP test) and
  # reuses moos_system's pymoos2 virtualenv; the same skip / CI=true rule as moos_system.
  catkin_install_python(PROGRAMS test/moos_ivp/test_moos_helm.py
    DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  catkin_run_tests_target(moos_ivp helm moos-ivp-helm-setup.xml
    COMMAND "${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/moos_ivp/run_moos_ivp_test.py \
--repo-root ${_repo_root} --build-dir ${CMAKE_BINARY_DIR}/moos_ivp \
--results-dir ${CATKIN_TEST_RESULTS_DIR} \
--junit ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/moos-ivp-helm-setup.xml \
--pymoos2 --venv ${CMAKE_CURRENT_BINARY_DIR}/moos_system/pymoos2_venv \
--rostest ${PROJECT_NAME} moos_helm.test"
    DEPENDENCIES frontseat_sim_node modem_sim ship_sim_node)
endif()
