# A shape in its own frame, centred on its centroid. Metres.
uint8 BOX=0
uint8 CYLINDER=1
uint8 BARREL=2
uint8 CONVEX=3
uint8 kind
geometry_msgs/Vector3 size
float64 radius
float64 end_radius
float64 mid_radius
float64 height
uint32 segments
geometry_msgs/Point[] vertices
