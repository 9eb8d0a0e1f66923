cmake_minimum_required(VERSION 3.10)
project(can_msgs)

find_package(catkin REQUIRED COMPONENTS geometry_msgs message_generation std_msgs)

add_message_files(
  FILES
  ActuatorState.msg
  Depth.msg
  Dvl.msg
  HelmCommand.msg
  ModemData.msg
  Innovation.msg
  NavStatus.msg
  OwttRange.msg
  RawSentence.msg
  SoundSpeedProfile.msg
)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(CATKIN_DEPENDS geometry_msgs message_runtime std_msgs)
