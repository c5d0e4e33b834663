# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(client_tests LABEL threads
  SOURCES daemon_client_test.cpp json_test.cpp warning_log_test.cpp
  LIBS robstride::client)
# On the one file that reads it: a path in every file's flags makes ccache miss in another clone.
set_source_files_properties(daemon_client_test.cpp PROPERTIES
  COMPILE_DEFINITIONS ROBSTRIDE_CYCLONEDDS_XML="file://${PROJECT_SOURCE_DIR}/config/cyclonedds.xml")

robstride_label_script_tests()
