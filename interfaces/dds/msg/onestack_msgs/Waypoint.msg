float64 x                       # world frame, m
float64 y
float64 heading                 # rad, used when has_heading
bool has_heading
int64 lanelet_id                # 0 = match by position
