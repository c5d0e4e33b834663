robstride_add_test_binary(can_tests
  SOURCES frame_text_test.cpp
  LIBS robstride::can)
