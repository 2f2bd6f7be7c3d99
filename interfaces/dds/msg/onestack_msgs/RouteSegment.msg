uint8 NONE=0
uint8 LEFT=1
uint8 RIGHT=2
int64 lanelet_id
uint8 change_after              # lane change to the next segment
float64 length                  # m, centerline
