# Faults injected while motors move; each scenario reports what it injected
# and what was lost.
robstride_add_test_binary(reliability_tests
  SOURCES fault_scenarios_test.cpp
  LIBS robstride::core robstride::sim fmt::fmt)
target_include_directories(reliability_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)

add_test(NAME "reliability: robstrided and robstride-sim SIGKILLed on vcan0"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/process_faults_vcan_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-sim>
          $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
set_tests_properties("reliability: robstrided and robstride-sim SIGKILLed on vcan0" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)
