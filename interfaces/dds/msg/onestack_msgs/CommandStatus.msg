# The bridge's decision on one inbound command (rt/operator/status): accepted = handed to
# the pipeline; otherwise the reason (source not allowed, stale sequence, too old, invalid).
std_msgs/Header header
string topic                    # operator/command or mission/request
string source
uint64 sequence_number
bool accepted
string reason
