# libFuzzer targets; configured with -DROBSTRIDE_FUZZ=ON and clang.
add_executable(fuzz_decode fuzz_decode.cpp)
target_link_libraries(fuzz_decode PRIVATE robstride::protocol robstride::can robstride_project_options)
target_link_options(fuzz_decode PRIVATE -fsanitize=fuzzer)
