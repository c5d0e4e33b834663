# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(dds_tests LABEL threads
  SOURCES access_policy_test.cpp bridge_test.cpp client_isolation_test.cpp command_check_test.cpp estop_burst_test.cpp
    event_kinds_test.cpp own_requests_test.cpp process_stamp_test.cpp request_scheduler_test.cpp state_rate_cap_test.cpp
    writer_sequences_test.cpp
  LIBS robstride::dds robstride::sim)
# Loopback only, like the daemon's own configuration.
target_compile_definitions(dds_tests PRIVATE
  ROBSTRIDE_CYCLONEDDS_XML="file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml")

# On the one file that reads it: a path in every file's flags makes ccache miss in another clone.
set_source_files_properties(event_kinds_test.cpp PROPERTIES COMPILE_DEFINITIONS ROBSTRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A client with unbounded strings in Request_, for the bounded-samples test.
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET unbounded_request_type FILES oversize/unbounded_request.idl)
add_executable(oversize_sender oversize/oversize_sender.c)
target_link_libraries(oversize_sender PRIVATE unbounded_request_type CycloneDDS::ddsc)
add_test(NAME "robstrided: oversize and out-of-bound DDS samples are dropped early, counted and rate-limited in the log"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/oversize_samples_test.sh $<TARGET_FILE:robstrided> $<TARGET_FILE:oversize_sender>
    $<TARGET_FILE:robstridectl> ${PROJECT_SOURCE_DIR})
# A sanitizer's allocator keeps freed memory (ASan's quarantine holds Cyclone's freed receive
# buffers): RSS means nothing there, and the script says it skips that bound.
if(ROBSTRIDE_SANITIZE)
  set_tests_properties("robstrided: oversize and out-of-bound DDS samples are dropped early, counted and rate-limited in the log"
    PROPERTIES ENVIRONMENT "ROBSTRIDE_SANITIZED=${ROBSTRIDE_SANITIZE}")
endif()

robstride_label_script_tests()
