# One detected object, or a static part of the container. Pose: object to world.
string id
string object_class
pilesafe_msgs/Shape shape
geometry_msgs/Pose pose
float64 confidence
bool is_static
float64[36] pose_covariance  # row-major over x y z, rot x y z; all zeros: exact
