# The HD map the stack drives on (latched): which file, its frame and its size.
std_msgs/Header header
string source                   # file name the map was read from
string projection               # utm | local_xy
GeoPoint origin                 # geodetic origin of the world frame
uint32 lanelets
uint32 areas
uint32 regulatory_elements
uint32 warnings                 # loader issues
uint32 errors
geometry_msgs/Point min         # bounding box of the map's points, world frame
geometry_msgs/Point max
