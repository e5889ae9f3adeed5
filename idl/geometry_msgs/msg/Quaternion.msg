# ROS 2 geometry_msgs/msg/Quaternion, field for field (the twin of Quaternion.idl).
float64 x
float64 y
float64 z
float64 w
