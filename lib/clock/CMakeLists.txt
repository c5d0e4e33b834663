# Time source shared by the CAN layer, the simulator and the control core.
add_library(robstride_clock INTERFACE)
add_library(robstride::clock ALIAS robstride_clock)
target_include_directories(robstride_clock INTERFACE include)
