# SPDX-License-Identifier: Apache-2.0
add_test(NAME "robstrided: --check, refused configs, named threads, SIGTERM stops every motor"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_cli_test.sh $<TARGET_FILE:robstrided> ${PROJECT_SOURCE_DIR})
add_test(NAME "robstrided through RobStride's USB-CAN serial adapter (a pty from robstride-sim --serial-pty)"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_serial_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-sim>
    $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
add_test(NAME "robstrided on vcan0 against robstride-sim"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_vcan_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-sim>
    ${PROJECT_SOURCE_DIR})
set_tests_properties("robstrided on vcan0 against robstride-sim" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)
add_test(NAME "robstrided on vcan0: forged feedback, MIT through a limit and canTimeout seen by candump"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_envelope_vcan_test.sh $<TARGET_FILE:robstrided>
    $<TARGET_FILE:robstride-sim> $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
set_tests_properties("robstrided on vcan0: forged feedback, MIT through a limit and canTimeout seen by candump"
  PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)

robstride_add_test_binary(daemon_tests LABEL threads
  SOURCES bus_monitor_test.cpp config_reload_test.cpp service_supervisor_test.cpp
  LIBS robstrided_service)

add_executable(notify_listener notify_listener.cpp)
target_link_libraries(notify_listener PRIVATE robstride_project_options)
add_test(NAME "robstrided: READY, STATUS and WATCHDOG to systemd, and a stalled bus thread stops the pings"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_notify_test.sh $<TARGET_FILE:robstrided>
    $<TARGET_FILE:notify_listener> ${PROJECT_SOURCE_DIR})
add_test(NAME "robstrided: SIGHUP applies limits live, names what needs a restart, ignores a broken file"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_reload_test.sh $<TARGET_FILE:robstrided> ${PROJECT_SOURCE_DIR})

# robstrided with the test fault points: never installed, only for the test below.
add_executable(robstrided_fault_injection ${PROJECT_SOURCE_DIR}/daemon/main.cpp fault_injection.cpp)
target_link_libraries(robstrided_fault_injection PRIVATE robstrided_main_deps)
add_test(NAME "robstrided: an exception in any thread is logged, stops every motor and exits 4"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_thread_death_test.sh $<TARGET_FILE:robstrided_fault_injection>
    ${PROJECT_SOURCE_DIR})
add_test(NAME "robstrided on vcan0: a cangen flood from foreign ids is counted and shed"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_flood_vcan_test.sh $<TARGET_FILE:robstrided>
    $<TARGET_FILE:robstride-sim> $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
set_tests_properties("robstrided on vcan0: a cangen flood from foreign ids is counted and shed"
  PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)
add_test(NAME "robstrided on vcan0: a set-id answered by a forger with the sniffed uid is refused"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_setid_forger_vcan_test.sh $<TARGET_FILE:robstrided>
    $<TARGET_FILE:robstride-sim> $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
set_tests_properties("robstrided on vcan0: a set-id answered by a forger with the sniffed uid is refused"
  PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)

robstride_label_script_tests()
