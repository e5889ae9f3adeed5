# ROS 2 geometry_msgs/msg/PoseWithCovariance, field for field (the twin of PoseWithCovariance.idl).
geometry_msgs/Pose pose
float64[36] covariance
