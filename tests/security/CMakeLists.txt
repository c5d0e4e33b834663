# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(security_tests LABEL unit
  SOURCES keystore_test.cpp
  LIBS robstride::security)

add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE robstride::security robstride::dds fmt::fmt robstride_project_options)

add_test(NAME "security: roles, unauthenticated, foreign-CA and expired participants against a secured robstrided"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_dds_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:robstridectl>
    $<TARGET_FILE:sine_client> $<TARGET_FILE:print_state> $<TARGET_FILE:security_probe> ${PROJECT_SOURCE_DIR})
set_tests_properties("security: roles, unauthenticated, foreign-CA and expired participants against a secured robstrided"
  PROPERTIES TIMEOUT 300)

robstride_label_script_tests()
