# SPDX-License-Identifier: Apache-2.0
find_package(CLI11 REQUIRED)

# Faults injected while motors move; each scenario reports what it injected
# and what was lost.
robstride_add_test_binary(reliability_tests LABEL threads
  SOURCES fault_scenarios_test.cpp
  LIBS robstride::core robstride::sim fmt::fmt)
target_include_directories(reliability_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)

add_test(NAME "reliability: robstrided and robstride-sim SIGKILLed on vcan0"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/process_faults_vcan_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-sim>
          $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
set_tests_properties("reliability: robstrided and robstride-sim SIGKILLed on vcan0" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)

add_test(NAME "reliability: malformed configurations are refused with their place and reason"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/malformed_configs_test.sh $<TARGET_FILE:robstrided>)

add_executable(dds_flood dds_flood.cpp)
target_link_libraries(dds_flood PRIVATE robstride::client CLI11::CLI11 fmt::fmt robstride_project_options)
add_test(NAME "reliability: a flood of 10 000 commands/s from 3 clients loses no answer and no newest setpoint"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dds_flood_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:dds_flood>
          ${PROJECT_SOURCE_DIR})
add_test(NAME "reliability: real-time soak at 80 % bus load for ROBSTRIDE_SOAK_SECONDS"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:dds_flood> ${PROJECT_SOURCE_DIR})
set_tests_properties("reliability: real-time soak at 80 % bus load for ROBSTRIDE_SOAK_SECONDS" PROPERTIES
  SKIP_RETURN_CODE 77)

robstride_label_script_tests()
