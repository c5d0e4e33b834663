# Mirrors robstride_msgs::msg::dds_::FoundMotor_ in idl/robstride_msgs.idl field for field.
uint8 id
uint8 host_id
uint8[8] uid
uint8 protocol
