# One object the arm may remove.
string id
float64 expected_cost
float64 p_safe
string[] would_move
string object_class
pilesafe_msgs/Shape shape
geometry_msgs/PoseWithCovariance pose  # object to world; the refined pose when refinement ran
uint32 samples  # pose samples behind p_safe
