# Mirrors robstride_msgs::msg::dds_::Reply_ in idl/robstride_msgs.idl field for field.
uint8 OK=0
uint8 TIMEOUT=1
uint8 REJECTED=2
uint8 MOTOR_ERROR=3
uint8 PROGRESS=4
uint8 BUSY=5
string<=127 client_id
uint64 request_id
uint8 status
string<=1023 message
uint16 param
float64 value
float64 expected
uint8[4] version
uint16 probed
uint16 to_probe
FoundMotor[<=127] found
