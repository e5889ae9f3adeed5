# A contact point-set between objects a and b; normal from a towards b, world frame.
uint8 POLYGON=0
uint8 SEGMENT=1
uint8 POINT=2
string a
string b
uint8 type
geometry_msgs/Point[] points
geometry_msgs/Vector3 normal
