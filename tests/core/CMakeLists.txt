robstride_add_test_binary(core_tests
  SOURCES
    bus_budget_test.cpp
    limits_test.cpp
    schedule_test.cpp
    triple_buffer_test.cpp
  LIBS robstride::core)
