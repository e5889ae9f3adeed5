# An object of the support graph.
string id
bool is_static
geometry_msgs/Point centroid
