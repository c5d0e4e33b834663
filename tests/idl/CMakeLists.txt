# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(idl_tests LABEL unit
  SOURCES ros2_mirror_test.cpp)
target_compile_definitions(idl_tests PRIVATE ROBSTRIDE_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")

add_test(NAME "idl: fastddsgen accepts idl/robstride_msgs.idl"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fastddsgen_test.sh ${PROJECT_SOURCE_DIR}/idl/robstride_msgs.idl)
set_tests_properties("idl: fastddsgen accepts idl/robstride_msgs.idl" PROPERTIES SKIP_RETURN_CODE 77 LABELS interface)

robstride_label_script_tests()
