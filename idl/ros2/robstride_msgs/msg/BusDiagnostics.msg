# Mirrors robstride_msgs::msg::dds_::BusDiagnostics_ in idl/robstride_msgs.idl field for field.
string bus
string interface
int64 wall_ns
float32 bus_load
int64 period_error_min_ns
int64 period_error_avg_ns
int64 period_error_p99_ns
int64 period_error_max_ns
uint64 overruns
uint64 frames_sent
uint64 frames_received
uint64 frames_dropped
uint64 send_failed
uint64 error_frames
uint64 decode_errors
string bus_state
MotorDiagnostics[<=32] motors
