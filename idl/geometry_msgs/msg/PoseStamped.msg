# ROS 2 geometry_msgs/msg/PoseStamped, field for field (the twin of PoseStamped.idl).
std_msgs/Header header
geometry_msgs/Pose pose
