robstride_add_test_binary(idl_tests
  SOURCES ros2_mirror_test.cpp)
target_compile_definitions(idl_tests PRIVATE ROBSTRIDE_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
