# rt/cairn/status (ROS 2: /cairn/status); mirrors cairn::msg::dds_::NodeStatus_.

uint8 HEALTH_OK=0                 # the levels of diagnostic_msgs/DiagnosticStatus
uint8 HEALTH_WARN=1
uint8 HEALTH_ERROR=2
uint8 HEALTH_STALE=3

std_msgs/Header header
string node_name
uint8 health                      # HEALTH_*
# Counters since the node started, over all its input topics.
uint64 received
uint64 accepted
uint64 rejected                   # malformed or inconsistent, never applied
uint64 duplicates                 # sequence number already applied
uint64 gaps                       # missing sequence numbers detected
StreamSequence[] acknowledged
string last_error                 # empty when none
