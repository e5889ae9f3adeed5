# rt/pilesafe/support/graph: who holds up whom, for one scan.
std_msgs/Header header
uint64 scan_id
pilesafe_msgs/Status status
string mode
pilesafe_msgs/GraphObject[] objects
pilesafe_msgs/Contact[] contacts
pilesafe_msgs/Relation[] act
pilesafe_msgs/Relation[] supp
float64 time_ms
string[] unexplained
pilesafe_msgs/TwoArmPair[] two_arm
uint32 samples
