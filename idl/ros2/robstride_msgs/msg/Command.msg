# Mirrors robstride_msgs::msg::dds_::Command_ in idl/robstride_msgs.idl field for field.
string<=127 client_id
uint64 sequence_number
MotorSetpoint[<=64] setpoints
