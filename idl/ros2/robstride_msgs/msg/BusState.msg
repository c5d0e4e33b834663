# Mirrors robstride_msgs::msg::dds_::BusState_ in idl/robstride_msgs.idl field for field.
string<=63 bus
uint64 sequence_number
int64 monotonic_ns
int64 wall_ns
int64 newest_feedback_ns
MotorState[<=32] motors
