uint8 CURVATURE=0
uint8 AXLE_STEERING=1
std_msgs/Header header
uint8 mode
float64 curvature               # 1/m (CURVATURE)
float64 front_steering          # rad (AXLE_STEERING)
float64 rear_steering
float64 acceleration            # m/s^2
float64 velocity                # m/s target
bool emergency_stop
