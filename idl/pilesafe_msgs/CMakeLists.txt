# pilesafe_msgs as a ROS 2 package (colcon build); not part of pilesafe's own build, which
# compiles the IDL beside these files with fastddsgen (idl/CMakeLists.txt).
cmake_minimum_required(VERSION 3.8)
project(pilesafe_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Candidate.msg"
  "msg/Candidates.msg"
  "msg/CellEvent.msg"
  "msg/Contact.msg"
  "msg/DetectedObject.msg"
  "msg/DetectedObjects.msg"
  "msg/GraphObject.msg"
  "msg/Health.msg"
  "msg/RefineResult.msg"
  "msg/RefinedObjects.msg"
  "msg/Relation.msg"
  "msg/Shape.msg"
  "msg/Status.msg"
  "msg/SupportGraph.msg"
  "msg/TwoArmPair.msg"
  DEPENDENCIES builtin_interfaces geometry_msgs std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
