# ROS 2 visualization_msgs/msg/MarkerArray, field for field (the twin of MarkerArray.idl).
visualization_msgs/Marker[] markers
