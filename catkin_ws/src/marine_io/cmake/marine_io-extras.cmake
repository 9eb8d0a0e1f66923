# marine_io_ros_free(<target>...): a ROS header included by a source of these targets fails to
# compile (CONTRIBUTING.md, "Layering"). Leaving ${catkin_INCLUDE_DIRS} out is not enough where
# ROS's headers sit in a system include dir (Debian installs them in /usr/include), so every
# <ros/*.h> is shadowed, first on the target's own include path, by a header that stops with
# #error. Message, tf2_ros, rosbag and nodelet headers all include <ros/...>: they stop too.
#catkin_lint: ignore_once literal_project_name
function(marine_io_ros_free)
  set(_poison ${CMAKE_BINARY_DIR}/marine_io_ros_free/include)
  if(NOT EXISTS ${_poison}/ros/ros.h)
    find_path(MARINE_IO_ROS_INCLUDE_ROOT ros/ros.h)
    if(MARINE_IO_ROS_INCLUDE_ROOT)
      file(GLOB _headers RELATIVE ${MARINE_IO_ROS_INCLUDE_ROOT} ${MARINE_IO_ROS_INCLUDE_ROOT}/ros/*.h)
    else()
      set(_headers ros/ros.h ros/time.h ros/types.h ros/serialization.h ros/console.h)
    endif()
    foreach(_h ${_headers})
      file(WRITE ${_poison}/${_h}
        "#error \"<${_h}> in a ROS-free target: ROS code belongs in src/ros/ (CONTRIBUTING.md)\"\n")
    endforeach()
  endif()
  foreach(_t ${ARGN})
    target_include_directories(${_t} BEFORE PRIVATE ${_poison})
  endforeach()
endfunction()

# marine_io_ros_glue(NODE <executable> SOURCES <src>... LINK <lib>...)
# The glue layout of every driver (CONTRIBUTING.md 1), built one way: <project>_ros from SOURCES
# (conversions and the <Name>Ros class) linked to LINK and marine_io_ros, the <project>_nodelet
# plugin library from src/ros/nodelet.cpp, and the node NODE from src/ros/node.cpp, all three
# with the catkin include dirs and installed. The package installs its headers,
# nodelet_plugins.xml, config and launch itself (catkin_lint checks those against package.xml).
#catkin_lint: ignore_once literal_project_name
function(marine_io_ros_glue)
  cmake_parse_arguments(G "" "NODE" "SOURCES;LINK" ${ARGN})
  set(_ros ${PROJECT_NAME}_ros)
  add_library(${_ros} ${G_SOURCES})
  target_include_directories(${_ros} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(${_ros} ${G_LINK} marine_io_ros ${catkin_LIBRARIES})
  add_dependencies(${_ros} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  add_library(${PROJECT_NAME}_nodelet src/ros/nodelet.cpp)
  add_executable(${G_NODE} src/ros/node.cpp)
  foreach(_t ${PROJECT_NAME}_nodelet ${G_NODE})
    target_include_directories(${_t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${_t} ${_ros} ${catkin_LIBRARIES})
  endforeach()
  install(TARGETS ${_ros} ${PROJECT_NAME}_nodelet ${G_NODE}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endfunction()

# marine_io_ros_gtest(<target> [ROSTEST <file.test>] <source>... [LINK <lib>...]
#                     [DEPENDS <target>...]): a gtest of ROS code, built one way: the catkin include
# dirs, LINK and the catkin libraries; a plain gtest (no roscore: message conversions) links
# gtest's main, a ROSTEST one brings its own (MARINE_IO_ROSTEST_MAIN) and is run by rostest.
# DEPENDS: what the test starts (nodes, nodelets), built before it.
#catkin_lint: ignore_once literal_project_name
function(marine_io_ros_gtest target)
  cmake_parse_arguments(G "" "ROSTEST" "LINK;DEPENDS" ${ARGN})
  if(G_ROSTEST)
    add_rostest_gtest(${target} ${G_ROSTEST} ${G_UNPARSED_ARGUMENTS})
    set(_main "")
  else()
    catkin_add_gtest(${target} ${G_UNPARSED_ARGUMENTS})
    set(_main gtest_main)
  endif()
  if(TARGET ${target})
    target_include_directories(${target} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(${target} ${G_LINK} ${catkin_LIBRARIES} ${_main})
    add_dependencies(${target} ${G_DEPENDS} ${catkin_EXPORTED_TARGETS})
  endif()
endfunction()

# marine_io_core_library(<target> SOURCES <src>... LINK <lib>...): a ROS-free library
# (CONTRIBUTING.md 7) built one way: only its package's include/ (public) and the ROS-free LINK
# targets, a ROS header refused at compile time (marine_io_ros_free), installed.
#catkin_lint: ignore_once literal_project_name
function(marine_io_core_library target)
  cmake_parse_arguments(C "" "" "SOURCES;LINK" ${ARGN})
  add_library(${target} ${C_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(${target} ${C_LINK})
  marine_io_ros_free(${target})
  install(TARGETS ${target}
    ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
    LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
endfunction()
