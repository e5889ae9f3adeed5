# ROS 2 builtin_interfaces/msg/Duration, field for field (the twin of Duration.idl).
int32 sec
uint32 nanosec
