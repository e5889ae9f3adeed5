# ROS 2 builtin_interfaces/msg/Time, field for field (the twin of Time.idl).
int32 sec
uint32 nanosec
