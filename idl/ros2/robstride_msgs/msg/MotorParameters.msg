# Mirrors robstride_msgs::msg::dds_::MotorParameters_ in idl/robstride_msgs.idl field for field.
string bus
string motor
ParameterValue[<=64] values
