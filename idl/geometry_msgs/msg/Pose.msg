# ROS 2 geometry_msgs/msg/Pose, field for field (the twin of Pose.idl).
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
