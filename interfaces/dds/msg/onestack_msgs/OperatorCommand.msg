# An operator's command to the stack: PAUSE brings the vehicle to a comfortable stop and
# holds it, STOP brakes at once and holds until a RESUME (a PAUSE does not lift it), RESUME
# releases either. RECORD_START / RECORD_STOP start and stop the trip recorder and leave
# the vehicle alone. Only sources on the bridge's command_sources are obeyed.
uint8 PAUSE=0
uint8 RESUME=1
uint8 STOP=2
uint8 RECORD_START=3
uint8 RECORD_STOP=4
std_msgs/Header header
uint8 command
string source                   # who sent it (host, tool, operator)
string reason
uint64 sequence_number          # per source, increasing; one not newer than the last accepted is stale
