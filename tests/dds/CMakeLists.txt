# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(dds_tests
  SOURCES access_policy_test.cpp bridge_test.cpp client_isolation_test.cpp estop_burst_test.cpp request_scheduler_test.cpp writer_sequences_test.cpp
  LIBS robstride::dds robstride::sim)
# Loopback only, like the daemon's own configuration.
target_compile_definitions(dds_tests PRIVATE
  ROBSTRIDE_CYCLONEDDS_XML="file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml")
