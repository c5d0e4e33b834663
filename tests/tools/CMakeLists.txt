# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(robstridectl_tests LABEL threads
  SOURCES command_line_test.cpp decode_command_test.cpp direct_ops_test.cpp motor_table_test.cpp
    telemetry_test.cpp
  LIBS robstridectl_commands robstride::sim)

# The issue's acceptance commands, run through the real binary.
add_test(NAME "robstridectl cli: decode param_read_reply"
  COMMAND sh -c "echo '11007FFD#1E7000000000F041' | $<TARGET_FILE:robstridectl> decode --json")
set_tests_properties("robstridectl cli: decode param_read_reply" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"type\":\"param_read_reply\",\"motor_id\":127,\"host_id\":253,\"index\":28702,\"param\":\"loc_kp\",\"status\":\"ok\",\"value\":30.0")
add_test(NAME "robstridectl cli: decode rs-03 feedback"
  COMMAND sh -c "echo '02000AFD#A6D4808C7FFF0140' | $<TARGET_FILE:robstridectl> decode --model rs-03 --json")
set_tests_properties("robstridectl cli: decode rs-03 feedback" PROPERTIES
  PASS_REGULAR_EXPRESSION "\"type\":\"feedback\",\"motor_id\":10,\"host_id\":253,\"mode\":\"reset\",\"faults\":\\[\\],\"position\":3\\.81[0-9]*,\"velocity\":0\\.08[0-9]*,\"torque\":-0\\.000[0-9]*,\"temperature\":32\\.0")
add_test(NAME "robstridectl cli: a bad line fails the run but not the decoding"
  COMMAND sh -c "printf 'nonsense\\n0300FD01#0000000000000000\\n' | $<TARGET_FILE:robstridectl> decode; echo exit=$?")
set_tests_properties("robstridectl cli: a bad line fails the run but not the decoding" PROPERTIES
  PASS_REGULAR_EXPRESSION "enable.*motor_id=1.*exit=1")
add_test(NAME "robstridectl cli: bus-check explains an interface it cannot open"
  COMMAND sh -c "$<TARGET_FILE:robstridectl> bus-check robstride-none0 2>&1; echo exit=$?")
set_tests_properties("robstridectl cli: bus-check explains an interface it cannot open" PROPERTIES
  PASS_REGULAR_EXPRESSION "(this kernel has no CAN support|'robstride-none0' does not exist).*exit=1")

add_test(NAME "robstridectl cli: a mistyped command gets a suggestion and exit 2"
  COMMAND sh -c "$<TARGET_FILE:robstridectl> scna 2>&1; echo exit=$?")
set_tests_properties("robstridectl cli: a mistyped command gets a suggestion and exit 2" PROPERTIES
  PASS_REGULAR_EXPRESSION "'scna' is not a command; did you mean 'scan'\\?.*Commands: .*status.*exit=2")
add_test(NAME "robstridectl cli: help COMMAND is COMMAND --help"
  COMMAND sh -c "$<TARGET_FILE:robstridectl> help param set; echo exit=$?")
set_tests_properties("robstridectl cli: help COMMAND is COMMAND --help" PROPERTIES
  PASS_REGULAR_EXPRESSION "Write a parameter.*--verify.*exit=0")
add_test(NAME "robstridectl cli: no command prints the help and exits 2"
  COMMAND sh -c "$<TARGET_FILE:robstridectl>; echo exit=$?")
set_tests_properties("robstridectl cli: no command prints the help and exits 2" PROPERTIES
  PASS_REGULAR_EXPRESSION "Subcommands:.*status.*exit=2")

set(web_program "")
if(TARGET robstride-web)
  set(web_program $<TARGET_FILE:robstride-web>)
endif()
add_test(NAME "robstridectl, robstrided, robstride-sim: man pages and bash completion from the command lines"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs_test.sh $<TARGET_FILE:robstridectl> $<TARGET_FILE:robstrided>
    $<TARGET_FILE:robstride-sim> ${web_program})
set_tests_properties("robstridectl, robstrided, robstride-sim: man pages and bash completion from the command lines"
  PROPERTIES LABELS docs)

add_test(NAME "robstridectl: every daemon command against robstrided on config/sim.yaml"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstridectl_daemon_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    ${PROJECT_SOURCE_DIR})

add_test(NAME "robstridectl record --format mcap: read back by @mcap/core and a ROS 2 CDR decoder, equal to the CSV"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/record_mcap_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    ${PROJECT_SOURCE_DIR} ${ROBSTRIDE_NODE_MODULES})
set_tests_properties("robstridectl record --format mcap: read back by @mcap/core and a ROS 2 CDR decoder, equal to the CSV"
  PROPERTIES SKIP_RETURN_CODE 77)

add_test(NAME "robstridectl and robstrided on a bus mixing the private and the MIT protocol"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstridectl_mit_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    ${PROJECT_SOURCE_DIR})

add_test(NAME "robstridectl on vcan0: MotorBridge forms and --direct against robstride-sim"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstridectl_vcan_test.sh $<TARGET_FILE:robstridectl>
    $<TARGET_FILE:robstride-sim> $<TARGET_FILE:robstrided> ${PROJECT_SOURCE_DIR})
set_tests_properties("robstridectl on vcan0: MotorBridge forms and --direct against robstride-sim" PROPERTIES
  SKIP_RETURN_CODE 77 LABELS vcan)

add_test(NAME "restart: robstridectl watch and record, robstride-web and sine_client follow a restarted robstrided"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/daemon_restart_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    $<TARGET_FILE:sine_client> ${PROJECT_SOURCE_DIR} ${web_program})

add_test(NAME "domain: robstrided --domain, ROBSTRIDE_DOMAIN in every client, completion on the typed domain"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/domain_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    $<TARGET_FILE:print_state> $<TARGET_FILE:sine_client> ${PROJECT_SOURCE_DIR})

add_test(NAME "robstridectl: only a build-tree binary may move the bus lock (ROBSTRIDE_TEST_LOCK_DIR)"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/lock_override_test.sh $<TARGET_FILE:robstridectl>)

# robstride-web is built only where Boost and npm are (ROBSTRIDE_WEB).
if(TARGET robstride-web)
  robstride_add_test_binary(robstride_web_tests LABEL threads
    SOURCES admission_test.cpp auth_throttle_test.cpp web_api_test.cpp web_backups_test.cpp web_foxglove_test.cpp
      web_jog_test.cpp
    LIBS robstride_web_gateway)
  add_test(NAME "robstride-web: the JSON API and the Python example against robstrided on config/sim.yaml"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstride_web_test.sh api $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-web>
      $<TARGET_FILE:robstridectl> $<TARGET_FILE:sine_client> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  add_test(NAME "robstride-web: the dashboard in headless Chromium (screenshot in build/web-dashboard.png)"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstride_web_test.sh browser $<TARGET_FILE:robstrided>
      $<TARGET_FILE:robstride-web> $<TARGET_FILE:robstridectl> $<TARGET_FILE:sine_client> ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR})
  set_tests_properties("robstride-web: the dashboard in headless Chromium (screenshot in build/web-dashboard.png)"
    PROPERTIES SKIP_RETURN_CODE 77 LABELS browser)
  add_test(NAME "robstride-web: the Foxglove protocol to @foxglove/ws-protocol's client, equal to robstridectl status"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/web_foxglove_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-web>
      $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR} ${ROBSTRIDE_NODE_MODULES})
  set_tests_properties("robstride-web: the Foxglove protocol to @foxglove/ws-protocol's client, equal to robstridectl status"
    PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME "robstride-web: the shipped Foxglove layout uses only advertised channels and .msg fields"
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_layout_test.py
      ${PROJECT_SOURCE_DIR}/tools/robstride-web/foxglove-layout.json ${PROJECT_SOURCE_DIR}/idl/ros2/robstride_msgs/msg)
  set_tests_properties("robstride-web: the shipped Foxglove layout uses only advertised channels and .msg fields"
    PROPERTIES LABELS docs)
  add_test(NAME "robstride-web: on a DDS-Security domain the gateway writes with its own identity's role"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstride_web_secure_test.sh $<TARGET_FILE:robstrided>
      $<TARGET_FILE:robstride-web> $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
endif()

robstride_label_script_tests()
