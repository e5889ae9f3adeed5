# ROS 2 std_msgs/msg/Header, field for field (the twin of Header.idl).
builtin_interfaces/Time stamp
string frame_id
