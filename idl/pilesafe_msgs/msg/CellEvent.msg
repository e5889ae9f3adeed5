# rt/pilesafe/cell/events: what the arm controller did.
uint8 OBJECT_REMOVED=0
uint8 GRASP_FAILED=1
uint8 RESCAN_REQUESTED=2
std_msgs/Header header
uint8 kind
string object_id
uint64 scan_id
string detail
