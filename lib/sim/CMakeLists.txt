# SPDX-License-Identifier: Apache-2.0
find_package(Threads REQUIRED)

# The simulated RobStride motor (firmware + physics), the simulated bus
# that carries its frames with their real timing, and RobStride's USB-CAN
# adapter on a pty for a serial port to reach them.
add_library(robstride_sim
  src/motor.cpp
  src/motor_mit.cpp
  src/motor_config.cpp
  src/parameter_store.cpp
  src/physics.cpp
  src/pty_adapter_port.cpp
  src/sim_bus.cpp)
add_library(robstride::sim ALIAS robstride_sim)
target_include_directories(robstride_sim PUBLIC include)
target_link_libraries(robstride_sim PUBLIC robstride::protocol robstride::can robstride::clock Threads::Threads
  PRIVATE robstride_project_options)
