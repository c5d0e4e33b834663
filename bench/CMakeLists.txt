# SPDX-License-Identifier: Apache-2.0
# Benchmarks (scripts/bench builds them with -DROBSTRIDE_BENCH=ON); never unit tests.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(benchmark REQUIRED)

add_executable(loop_timing loop_timing.cpp answering_port.cpp)
target_link_libraries(loop_timing PRIVATE robstride::core robstride::sim CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt robstride_project_options)

add_executable(codec_bench codec_bench.cpp)
target_link_libraries(codec_bench PRIVATE robstride::protocol benchmark::benchmark robstride_project_options)

add_executable(bus_capacity bus_capacity.cpp)
target_link_libraries(bus_capacity PRIVATE robstride::core robstride::sim CLI11::CLI11 nlohmann_json::nlohmann_json
  fmt::fmt robstride_project_options)

add_executable(latency latency.cpp)
target_link_libraries(latency PRIVATE robstride::dds robstride::security robstride::core robstride::sim CLI11::CLI11
  nlohmann_json::nlohmann_json fmt::fmt robstride_project_options)
