robstride_add_test_binary(security_tests
  SOURCES keystore_test.cpp
  LIBS robstride::security)
