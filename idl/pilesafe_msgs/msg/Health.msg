# rt/pilesafe/health: one message per service per period.
uint8 STARTING=0
uint8 OK=1
uint8 DEGRADED=2
uint8 STOPPING=3
uint16 INTERFACE_VERSION=1
std_msgs/Header header
string service
uint8 state
uint64 last_scan_id
float64 processing_time_ms
uint64 received
uint64 published
uint64 rejected
string detail
uint16 interface_version
string software_version
