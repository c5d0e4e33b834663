# Mirrors robstride_msgs::msg::dds_::ParameterValue_ in idl/robstride_msgs.idl field for field.
uint16 index
string<=31 name
float64 value
