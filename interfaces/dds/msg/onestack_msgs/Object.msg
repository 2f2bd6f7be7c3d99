# A tracked dynamic object (TCS-AD paper, Sec. II-C).
uint8 UNKNOWN=0
uint8 CAR=1
uint8 TRUCK=2
uint8 BUS=3
uint8 BICYCLE=4
uint8 MOTORCYCLE=5
uint8 PEDESTRIAN=6
uint8 ANIMAL=7
uint64 id
uint8 classification
float64 class_confidence
geometry_msgs/Point position    # world frame, box centre
geometry_msgs/Vector3 extent    # length, width, height
float64 heading
float64 velocity
float64 acceleration
float64 yaw_rate
float64[25] covariance          # x, y, heading, v, yaw rate
PredictedTrajectory[] predictions
