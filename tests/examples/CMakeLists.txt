# SPDX-License-Identifier: Apache-2.0
add_test(NAME "examples: C and C++ clients against robstrided on config/sim.yaml"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:print_state>
    $<TARGET_FILE:sine_client> ${PROJECT_SOURCE_DIR})

robstride_label_script_tests()
