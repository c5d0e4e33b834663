# Mirrors robstride_msgs::msg::dds_::Event_ in idl/robstride_msgs.idl field for field.
string bus
string motor
string kind
string message
int64 wall_ns
