# Mirrors robstride_msgs::msg::dds_::MotorSetpoint_ in idl/robstride_msgs.idl field for field.
string<=63 motor
uint8 mode
float32 position
float32 velocity
float32 kp
float32 kd
float32 torque
float32 current
float32 velocity_limit
float32 current_limit
float32 acceleration
