# The trajectory contract between planner, guards and controller (TCS-AD paper, Sec. II-E):
# equidistant points, strictly increasing generation per producer.
std_msgs/Header header
uint64 generation
uint32 car_index       # first point at or ahead of the vehicle
float64 spacing        # m between consecutive points
GeoPoint reference     # geodetic origin of the Cartesian frame
Curvepoint[] points    # the valid points only
