# SPDX-License-Identifier: Apache-2.0
# Compiler settings shared by every project target. Third-party headers are
# included as SYSTEM so that -Werror applies to our code only.

add_library(robstride_project_options INTERFACE)
target_compile_options(robstride_project_options INTERFACE
  -Wall -Wextra -Wpedantic -Werror
  -Wshadow -Wconversion -Wsign-conversion -Wcast-align -Wimplicit-fallthrough
  $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual>)

if(ROBSTRIDE_SANITIZE STREQUAL "address")
  set(robstride_sanitizer_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
elseif(ROBSTRIDE_SANITIZE STREQUAL "thread")
  set(robstride_sanitizer_flags -fsanitize=thread -fno-omit-frame-pointer)
elseif(NOT ROBSTRIDE_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ROBSTRIDE_SANITIZE='${ROBSTRIDE_SANITIZE}' is not one of '', 'address', 'thread'")
endif()

if(robstride_sanitizer_flags)
  target_compile_options(robstride_project_options INTERFACE ${robstride_sanitizer_flags})
  target_link_options(robstride_project_options INTERFACE ${robstride_sanitizer_flags})
endif()

if(ROBSTRIDE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROBSTRIDE_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  target_compile_options(robstride_project_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined)
  target_link_options(robstride_project_options INTERFACE -fsanitize=address,undefined)
endif()
