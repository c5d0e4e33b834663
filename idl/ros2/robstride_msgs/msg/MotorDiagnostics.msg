# Mirrors robstride_msgs::msg::dds_::MotorDiagnostics_ in idl/robstride_msgs.idl field for field.
string name
uint64 replies
uint64 missed_replies
uint64 timeouts
uint64 clamped_setpoints
uint64 rejected_setpoints
uint64 mode_switches
int64 feedback_age_ns
