# ROS 2 geometry_msgs/msg/Point, field for field (the twin of Point.idl).
float64 x
float64 y
float64 z
