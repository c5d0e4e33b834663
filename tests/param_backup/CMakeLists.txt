# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(param_backup_tests LABEL unit
  SOURCES param_backup_test.cpp
  LIBS robstride::param_backup)
