# rt/pilesafe/decision/candidates: the ranking for one scan, best first, or why there is none.
std_msgs/Header header
uint64 scan_id
pilesafe_msgs/Status status
string mode
pilesafe_msgs/Candidate[] ranking
builtin_interfaces/Time decided_at
uint64 decision_id
string[] unexplained
pilesafe_msgs/TwoArmPair[] two_arm
