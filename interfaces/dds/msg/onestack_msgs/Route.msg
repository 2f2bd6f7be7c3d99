std_msgs/Header header
string mission_id
uint64 revision
RouteSegment[] segments
float64 length
bool has_goal
geometry_msgs/Point goal
