add_test(NAME "robstrided: --check, refused configs, SIGTERM stops every motor"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_cli_test.sh $<TARGET_FILE:robstrided> ${PROJECT_SOURCE_DIR})
add_test(NAME "robstrided on vcan0 against robstride-sim"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robstrided_vcan_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstride-sim>)
set_tests_properties("robstrided on vcan0 against robstride-sim" PROPERTIES SKIP_RETURN_CODE 77 LABELS vcan)
