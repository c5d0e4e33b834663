# Mirrors robstride_msgs::msg::dds_::MotorDiagnostics_ in idl/robstride_msgs.idl field for field.
string<=63 name
uint64 replies
uint64 missed_replies
uint64 timeouts
uint64 clamped_setpoints
uint64 rejected_setpoints
uint64 mode_switches
int64 feedback_age_ns
uint64 position_limit_hits
uint64 implausible_replies
uint64 guard_clamped
uint64 guard_blocked
uint64 param_drifts
uint64 duplicate_windows
uint64 stores
