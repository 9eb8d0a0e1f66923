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
