# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(sim_tests LABEL threads
  SOURCES
    motor_control_test.cpp
    physics_test.cpp
    motor_faults_test.cpp
    motor_mit_test.cpp
    motor_protocol_test.cpp
    sim_bus_test.cpp
  LIBS robstride::sim)

add_test(NAME "robstride-sim on vcan0 with cansend/candump"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan/robstride_sim_vcan_test.sh $<TARGET_FILE:robstride-sim>)
set_tests_properties("robstride-sim on vcan0 with cansend/candump" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)

robstride_label_script_tests()
