robstride_add_test_binary(simconfig_tests
  SOURCES sim_config_test.cpp
  LIBS robstride::simconfig)
target_compile_definitions(simconfig_tests PRIVATE ROBSTRIDE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
