# Mirrors robstride_msgs::msg::dds_::MotorParameters_ in idl/robstride_msgs.idl field for field.
string<=63 bus
string<=63 motor
ParameterValue[<=64] values
