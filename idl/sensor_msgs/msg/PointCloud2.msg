# ROS 2 sensor_msgs/msg/PointCloud2, field for field (the twin of PointCloud2.idl).
std_msgs/Header header
uint32 height
uint32 width
sensor_msgs/PointField[] fields
bool    is_bigendian
uint32  point_step
uint32  row_step
uint8[] data
bool is_dense
