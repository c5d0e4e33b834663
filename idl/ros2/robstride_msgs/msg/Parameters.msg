# Mirrors robstride_msgs::msg::dds_::Parameters_ in idl/robstride_msgs.idl field for field.
MotorParameters[<=128] motors
