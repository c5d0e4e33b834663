# SPDX-License-Identifier: Apache-2.0
# zlib: its crc32() is the CRC-32 MCAP's checksums use (Debian's zlib1g-dev).
find_package(ZLIB REQUIRED)

# MCAP files (mcap.dev/spec): the writer robstridectl record and robstride-web's recorder use.
# No Debian package provides one for C++; readers of the files are independent (@mcap/core in the
# tests, Foxglove, ros2 bag).
add_library(robstride_mcap
  src/writer.cpp)
add_library(robstride::mcap ALIAS robstride_mcap)
target_include_directories(robstride_mcap PUBLIC include)
target_link_libraries(robstride_mcap PRIVATE ZLIB::ZLIB robstride_project_options)
