# Mirrors robstride_msgs::msg::dds_::Event_ in idl/robstride_msgs.idl field for field.
string<=63 bus
string<=63 motor
string<=31 kind
string<=1023 message
int64 wall_ns
