cmake_minimum_required(VERSION 3.10)
project(can_tools)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS can_msgs can_nav rosbag sensor_msgs)
# marine_io for marine_io_ros_free() (CMake) and, through can_nav_core, its sound-speed profiles.
find_package(marine_io REQUIRED)
# imgcodecs only for the tests that read figures back: linked into a tool it pulls GDAL and
# about 120 more libraries into its start-up (0.1-0.15 s per run); src/png.cpp writes them.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Ceres REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_lib ${PROJECT_NAME}_figures ${PROJECT_NAME}_identification
    ${PROJECT_NAME}_ros ${PROJECT_NAME}_bound
  CATKIN_DEPENDS can_msgs can_nav rosbag sensor_msgs
  DEPENDS CERES OpenCV YAML_CPP ZLIB
)

# Dive reading, the offline runner, scoring and figures: ROS-free. It gets only include/,
# OpenCV (its imported targets carry the include dirs) and can_nav's ROS-free libraries (targets, not catkin_INCLUDE_DIRS or
# catkin_LIBRARIES), so a stray ROS include fails to compile, on top of scripts/lint.sh
# layering. Bags are the ROS side's (can_tools_ros).
add_library(${PROJECT_NAME}_lib
  src/dataset.cpp
  src/evaluation.cpp
  src/model_check.cpp
)
target_include_directories(${PROJECT_NAME}_lib PUBLIC include)
target_link_libraries(${PROJECT_NAME}_lib PUBLIC can_nav_core can_nav_config yaml-cpp Threads::Threads)
target_compile_options(${PROJECT_NAME}_lib PRIVATE -Wall -Wextra)
# Figures (OpenCV drawing, our PNG writer) apart: mapping OpenCV and the BLAS, TBB and X11
# libraries behind it was 8 of evaluate's 13 ms of start-up, paid by every --no-figures run.
add_library(${PROJECT_NAME}_figures src/figures.cpp src/plot.cpp src/png.cpp)
target_link_libraries(${PROJECT_NAME}_figures PUBLIC ${PROJECT_NAME}_lib opencv_core
  opencv_imgproc ZLIB::ZLIB)
target_compile_options(${PROJECT_NAME}_figures PRIVATE -Wall -Wextra)
# Identification (Ceres and its solvers) apart, so that evaluate does not load them.
add_library(${PROJECT_NAME}_identification src/identification.cpp)
target_link_libraries(${PROJECT_NAME}_identification PUBLIC ${PROJECT_NAME}_lib Ceres::ceres)
target_compile_options(${PROJECT_NAME}_identification PRIVATE -Wall -Wextra)

# ROS side: a dive as a bag of the project's topics and back (can_nav's conversions, rosbag).
# Only this library sees the catkin include dirs, privately: its header is ROS-free.
add_library(${PROJECT_NAME}_ros src/ros/dive_to_bag.cpp)
target_include_directories(${PROJECT_NAME}_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_ros PUBLIC ${PROJECT_NAME}_figures PRIVATE ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_ros PRIVATE -Wall -Wextra)
add_dependencies(${PROJECT_NAME}_ros ${catkin_EXPORTED_TARGETS})

# The tools. evaluate and identify read bags too (through can_tools_ros); their sources stay
# ROS-free. evaluate itself links neither ROS nor OpenCV: it becomes evaluate_figures (the same
# source with the figures) unless --no-figures, and for --bag evaluate_bag, the same source
# with can_tools_ros (loading ROS took a quarter of a whole run on a dive folder).
add_executable(evaluate src/evaluate_main.cpp)
target_link_libraries(evaluate ${PROJECT_NAME}_lib)
add_executable(evaluate_bag src/evaluate_main.cpp)
target_link_libraries(evaluate_bag ${PROJECT_NAME}_ros ${PROJECT_NAME}_figures)
target_compile_definitions(evaluate_bag PRIVATE CAN_TOOLS_EVALUATE_BAGS CAN_TOOLS_EVALUATE_FIGURES)
add_executable(evaluate_figures src/evaluate_main.cpp)
target_link_libraries(evaluate_figures ${PROJECT_NAME}_figures)
target_compile_definitions(evaluate_figures PRIVATE CAN_TOOLS_EVALUATE_FIGURES)
add_dependencies(evaluate evaluate_bag evaluate_figures)
# smooth: the same source, the RTS run by default; it hands --bag and figures to the same two.
add_executable(smooth src/evaluate_main.cpp)
target_link_libraries(smooth ${PROJECT_NAME}_lib)
target_compile_definitions(smooth PRIVATE CAN_TOOLS_SMOOTH_TOOL)
add_dependencies(smooth evaluate_bag evaluate_figures)
# Where the prior model's overlay is (evaluate without --model); an install space is searched
# on CMAKE_PREFIX_PATH.
foreach(tool evaluate evaluate_bag evaluate_figures smooth)
  target_compile_definitions(${tool} PRIVATE CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
endforeach()
add_executable(model_check src/model_check_main.cpp)
target_link_libraries(model_check ${PROJECT_NAME}_lib)
add_executable(identify src/identify_main.cpp)
target_link_libraries(identify ${PROJECT_NAME}_ros ${PROJECT_NAME}_identification
  ${PROJECT_NAME}_figures)
# Target names are global in a catkin_make workspace: prefix, keep the rosrun name.
add_executable(${PROJECT_NAME}_import src/ros/import_main.cpp)
set_target_properties(${PROJECT_NAME}_import PROPERTIES OUTPUT_NAME import)
target_include_directories(${PROJECT_NAME}_import SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_import ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
add_executable(compare src/compare_main.cpp)
target_link_libraries(compare ${PROJECT_NAME}_figures yaml-cpp)
# The posterior Cramer-Rao bound (docs/can_tools_bound.md): ROS-free; `bound` draws with
# can_tools_figures. Prefixed target, rosrun name `bound`.
add_library(${PROJECT_NAME}_bound src/bound.cpp src/bound_dive.cpp src/bound_plan.cpp)
target_link_libraries(${PROJECT_NAME}_bound PUBLIC ${PROJECT_NAME}_lib)
target_compile_options(${PROJECT_NAME}_bound PRIVATE -Wall -Wextra)
add_executable(${PROJECT_NAME}_bound_tool src/bound_figures.cpp src/bound_main.cpp)
set_target_properties(${PROJECT_NAME}_bound_tool PROPERTIES OUTPUT_NAME bound)
target_link_libraries(${PROJECT_NAME}_bound_tool ${PROJECT_NAME}_bound ${PROJECT_NAME}_figures)
target_compile_definitions(${PROJECT_NAME}_bound_tool PRIVATE
  CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
marine_io_ros_free(${PROJECT_NAME}_bound ${PROJECT_NAME}_bound_tool)
install(TARGETS ${PROJECT_NAME}_bound ${PROJECT_NAME}_bound_tool
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Every target built from sources outside src/ros/ (evaluate_bag and identify read bags through
# can_tools_ros, but their own sources are ROS-free).
marine_io_ros_free(${PROJECT_NAME}_lib ${PROJECT_NAME}_figures ${PROJECT_NAME}_identification
  compare evaluate evaluate_bag evaluate_figures identify model_check smooth)

install(TARGETS ${PROJECT_NAME}_figures ${PROJECT_NAME}_identification ${PROJECT_NAME}_import
  ${PROJECT_NAME}_lib ${PROJECT_NAME}_ros compare evaluate evaluate_bag evaluate_figures
  identify model_check smooth
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
catkin_install_python(PROGRAMS scripts/harder_dive.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME} test/test_dataset.cpp test/test_regression.cpp)
  target_link_libraries(test_${PROJECT_NAME} ${PROJECT_NAME}_ros ${PROJECT_NAME}_lib gtest_main)
  catkin_add_gtest(test_${PROJECT_NAME}_import test/test_import.cpp)
  target_include_directories(test_${PROJECT_NAME}_import SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(test_${PROJECT_NAME}_import ${PROJECT_NAME}_ros ${catkin_LIBRARIES} gtest_main)
  add_dependencies(test_${PROJECT_NAME}_import evaluate evaluate_bag evaluate_figures)
  target_compile_definitions(test_${PROJECT_NAME}_import PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_TOOLS_EVALUATE="$<TARGET_FILE:evaluate>")
  target_compile_definitions(test_${PROJECT_NAME} PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
  # Multi-dive identification on dives simulated by the model itself (a few seconds each).
  catkin_add_gtest(test_${PROJECT_NAME}_identification test/test_identification_multi.cpp TIMEOUT 300)
  target_link_libraries(test_${PROJECT_NAME}_identification ${PROJECT_NAME}_identification gtest_main)
  # Scoring (accuracy and consistency) against values worked out by hand.
  catkin_add_gtest(test_${PROJECT_NAME}_consistency test/test_consistency_metrics.cpp
    test/test_scoring.cpp)
  target_link_libraries(test_${PROJECT_NAME}_consistency ${PROJECT_NAME}_figures opencv_imgcodecs gtest_main)
  catkin_add_gtest(test_${PROJECT_NAME}_png test/test_png.cpp)
  target_link_libraries(test_${PROJECT_NAME}_png ${PROJECT_NAME}_figures opencv_imgcodecs gtest_main)
  # harder_dive.py current against kinematics worked out by hand (runs python3).
  catkin_add_gtest(test_${PROJECT_NAME}_harder_current test/test_harder_current.cpp
   )
  target_link_libraries(test_${PROJECT_NAME}_harder_current ${PROJECT_NAME}_lib gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_harder_current PRIVATE
    CAN_TOOLS_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
  # The identification residual's Jacobians against central differences. The test includes
  # identification.cpp (to reach its anonymous namespace), so it links dataset.cpp and can_nav
  # instead of can_tools_lib.
  catkin_add_gtest(test_${PROJECT_NAME}_segment_cost test/test_segment_cost.cpp src/dataset.cpp
   )
  target_include_directories(test_${PROJECT_NAME}_segment_cost PRIVATE include)
  target_link_libraries(test_${PROJECT_NAME}_segment_cost can_nav_core can_nav_config yaml-cpp gtest_main)
  # Corrupt rows through evaluate and identify (--strict or not), and identify twice on a short
  # copy of lawnmower_a giving the same model (about 20 s).
  catkin_add_gtest(test_${PROJECT_NAME}_corrupt_dive test/test_corrupt_dive.cpp TIMEOUT 300)
  target_link_libraries(test_${PROJECT_NAME}_corrupt_dive ${PROJECT_NAME}_identification gtest_main)
  add_dependencies(test_${PROJECT_NAME}_corrupt_dive evaluate evaluate_bag evaluate_figures
    identify)
  target_compile_definitions(test_${PROJECT_NAME}_corrupt_dive PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_TOOLS_EVALUATE="$<TARGET_FILE:evaluate>"
    CAN_TOOLS_IDENTIFY="$<TARGET_FILE:identify>"
    CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
  # The bound against closed forms, and the tool on dive folders without truth or DVL.
  catkin_add_gtest(test_${PROJECT_NAME}_bound test/test_bound.cpp TIMEOUT 120)
  target_link_libraries(test_${PROJECT_NAME}_bound ${PROJECT_NAME}_bound gtest_main)
  add_dependencies(test_${PROJECT_NAME}_bound ${PROJECT_NAME}_bound_tool)
  target_compile_definitions(test_${PROJECT_NAME}_bound PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_TOOLS_BOUND="$<TARGET_FILE:${PROJECT_NAME}_bound_tool>")
  # smooth end to end on a short copy of lawnmower_a, with and without truth and DVL.
  catkin_add_gtest(test_${PROJECT_NAME}_smooth test/test_smooth.cpp TIMEOUT 300)
  target_link_libraries(test_${PROJECT_NAME}_smooth ${PROJECT_NAME}_lib gtest_main)
  add_dependencies(test_${PROJECT_NAME}_smooth evaluate evaluate_bag evaluate_figures smooth)
  target_compile_definitions(test_${PROJECT_NAME}_smooth PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_TOOLS_EVALUATE="$<TARGET_FILE:evaluate>"
    CAN_TOOLS_SMOOTH="$<TARGET_FILE:smooth>"
    CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
  # Identifies a model (about 40 s): the paper's workflow, issue 3's acceptance figures.
  catkin_add_gtest(test_${PROJECT_NAME}_workflow test/test_workflow.cpp TIMEOUT 300)
  target_link_libraries(test_${PROJECT_NAME}_workflow ${PROJECT_NAME}_identification gtest_main)
  target_compile_definitions(test_${PROJECT_NAME}_workflow PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_TOOLS_SCRIPTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scripts")
endif()
