# ROS 2 geometry_msgs/msg/Vector3, field for field (the twin of Vector3.idl).
float64 x
float64 y
float64 z
