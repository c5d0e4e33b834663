find_package(CLI11 REQUIRED)

find_package(spdlog REQUIRED)

add_executable(robstrided main.cpp bus_monitor.cpp logging.cpp)
target_link_libraries(robstrided PRIVATE robstride::config robstride::core robstride::sim robstride::can robstride::dds CLI11::CLI11
  spdlog::spdlog fmt::fmt robstride_project_options)
