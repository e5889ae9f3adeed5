# ROS 2 visualization_msgs/msg/MeshFile, field for field (the twin of MeshFile.idl).
string filename
uint8[] data
