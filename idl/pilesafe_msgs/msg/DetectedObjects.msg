# rt/pilesafe/objects/detected: the objects of one scan, in the world frame.
std_msgs/Header header
uint64 scan_id
bool complete
float64 contact_tolerance
float64 friction_max
pilesafe_msgs/DetectedObject[] objects
