# ROS 2 visualization_msgs/msg/UVCoordinate, field for field (the twin of UVCoordinate.idl).
float32 u
float32 v
