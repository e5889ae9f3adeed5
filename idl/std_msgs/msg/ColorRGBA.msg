# ROS 2 std_msgs/msg/ColorRGBA, field for field (the twin of ColorRGBA.idl).
float32 r
float32 g
float32 b
float32 a
