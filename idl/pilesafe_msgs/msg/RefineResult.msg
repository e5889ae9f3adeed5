# How the refiner's search went (thesis chapter 4).
string algorithm
bool success
string why
uint32 nodes
uint32 depth
float64 time_ms
float64 initial_total_dop
float64 final_total_dop
geometry_msgs/Vector3[] translations
float64[] moved_m
float64[] rotated_deg
string[] left_bound
bool settled
