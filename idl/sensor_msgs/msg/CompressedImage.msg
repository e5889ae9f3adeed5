# ROS 2 sensor_msgs/msg/CompressedImage, field for field (the twin of CompressedImage.idl).
std_msgs/Header header
string format
uint8[] data
