# A mission for the mission stage (TCS-AD paper, Sec. II-A).
uint8 NEW=0
uint8 APPEND=1
uint8 CANCEL=2
std_msgs/Header header
string mission_id
uint8 kind
Waypoint[] goals                # driven in order; the last one is the destination
string source                   # who sent it: checked against the bridge's command_sources
uint64 sequence_number          # per source, increasing; one not newer than the last accepted is stale
