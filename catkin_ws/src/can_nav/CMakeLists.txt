cmake_minimum_required(VERSION 3.10)
project(can_nav)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(yaml-cpp REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_core ${PROJECT_NAME}_config
  DEPENDS CERES EIGEN3 GeographicLib YAML_CPP
)

# The ROS-free estimator core: standard library, Eigen, Ceres (Jets), GeographicLib only.
add_library(${PROJECT_NAME}_core
  src/core/navigator.cpp
  src/core/observations.cpp
  src/core/params.cpp
  src/core/process_model.cpp
  src/core/vehicle_model.cpp
)
# GeographicLib's headers live in /usr/include, already on every path.
target_include_directories(${PROJECT_NAME}_core PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_core PUBLIC Ceres::ceres ${GeographicLib_LIBRARIES})
target_compile_options(${PROJECT_NAME}_core PRIVATE -Wall -Wextra)

# YAML files of the estimator (model and parameters); ROS-free as well.
add_library(${PROJECT_NAME}_config src/config/config_io.cpp)
target_link_libraries(${PROJECT_NAME}_config PUBLIC ${PROJECT_NAME}_core yaml-cpp)
target_compile_options(${PROJECT_NAME}_config PRIVATE -Wall -Wextra)

install(TARGETS ${PROJECT_NAME}_config ${PROJECT_NAME}_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_${PROJECT_NAME}_core
    test/test_geometry.cpp
    test/test_vehicle_model.cpp
    test/test_process_model.cpp
    test/test_observations.cpp
    test/test_navigator.cpp
    test/test_config_io.cpp
    test/test_main.cpp
  )
  target_link_libraries(test_${PROJECT_NAME}_core ${PROJECT_NAME}_core ${PROJECT_NAME}_config)
  target_compile_definitions(test_${PROJECT_NAME}_core PRIVATE
    CAN_NAV_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
endif()
