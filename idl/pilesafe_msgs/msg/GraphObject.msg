# An object of the support graph.
string id
bool is_static
geometry_msgs/Point centroid
string object_class
pilesafe_msgs/Shape shape
geometry_msgs/PoseWithCovariance pose  # world frame; the refined pose when refinement ran
float64 p_safe  # P(removing it moves nothing) over the graph's pose samples; with 1 sample, 1 or 0
