uint8 IDLE=0
uint8 PLANNING=1
uint8 DRIVING=2
uint8 ARRIVED=3
uint8 REJECTED=4
uint8 FAILED=5
std_msgs/Header header
string mission_id
uint8 state
string reason                   # why rejected / failed
uint32 goals_reached
uint32 goals_total
float64 remaining_m
