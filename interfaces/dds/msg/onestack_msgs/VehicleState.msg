std_msgs/Header header
float64 speed                   # m/s, signed along the heading
float64 acceleration
float64 yaw_rate
float64 front_steering          # rad, road-wheel angle
float64 rear_steering
float64 odometer                # m
bool autonomous
