# Where the vehicle may drive (TCS-AD paper, Sec. II-D): left and right boundaries in
# driving direction, and the lane's speed limit at each left-boundary point.
std_msgs/Header header
uint64 route_revision
geometry_msgs/Point[] left
geometry_msgs/Point[] right
float64[] speed_limit           # m/s
