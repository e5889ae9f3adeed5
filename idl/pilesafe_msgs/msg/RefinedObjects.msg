# rt/pilesafe/objects/refined: the detection with inter-penetrations resolved.
std_msgs/Header header
uint64 scan_id
pilesafe_msgs/Status status
bool complete
float64 contact_tolerance
float64 friction_max
pilesafe_msgs/DetectedObject[] objects
pilesafe_msgs/RefineResult result
