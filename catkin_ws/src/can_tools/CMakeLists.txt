cmake_minimum_required(VERSION 3.10)
project(can_tools)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED COMPONENTS can_nav)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES can_tools_lib
  CATKIN_DEPENDS can_nav
  DEPENDS OpenCV YAML_CPP
)

include_directories(include ${catkin_INCLUDE_DIRS})

# Dive reading, the offline runner, scoring and figures: ROS-free.
add_library(can_tools_lib
  src/dataset.cpp
  src/evaluation.cpp
  src/figures.cpp
  src/identification.cpp
  src/model_check.cpp
  src/plot.cpp
)
target_include_directories(can_tools_lib SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(can_tools_lib ${catkin_LIBRARIES} ${OpenCV_LIBS} yaml-cpp)
target_compile_options(can_tools_lib PRIVATE -Wall -Wextra)

add_executable(evaluate src/evaluate_main.cpp)
target_link_libraries(evaluate can_tools_lib ${catkin_LIBRARIES})
add_executable(model_check src/model_check_main.cpp)
target_link_libraries(model_check can_tools_lib ${catkin_LIBRARIES})
add_executable(identify src/identify_main.cpp)
target_link_libraries(identify can_tools_lib ${catkin_LIBRARIES})
add_executable(compare src/compare_main.cpp)
target_link_libraries(compare can_tools_lib ${catkin_LIBRARIES} yaml-cpp)

install(TARGETS can_tools_lib evaluate compare model_check identify
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_can_tools test/test_dataset.cpp test/test_regression.cpp test/test_main.cpp)
  target_link_libraries(test_can_tools can_tools_lib ${catkin_LIBRARIES})
  target_compile_definitions(test_can_tools PRIVATE
    CAN_TOOLS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/test/data"
    CAN_NAV_CONFIG_DIR="${can_nav_SOURCE_PREFIX}/config")
endif()
