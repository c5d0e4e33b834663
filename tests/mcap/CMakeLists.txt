# SPDX-License-Identifier: Apache-2.0
add_executable(mcap_write_sample write_sample.cpp)
target_link_libraries(mcap_write_sample PRIVATE robstride::mcap robstride_project_options)

add_test(NAME "mcap: the writer's file read back by @mcap/core (indexed and streamed, CRCs checked)"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap_test.sh $<TARGET_FILE:mcap_write_sample> ${ROBSTRIDE_NODE_MODULES}
    ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties("mcap: the writer's file read back by @mcap/core (indexed and streamed, CRCs checked)"
  PROPERTIES SKIP_RETURN_CODE 77 LABELS unit)

robstride_label_script_tests()
