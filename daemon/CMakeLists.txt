find_package(CLI11 REQUIRED)

add_executable(robstrided main.cpp)
target_link_libraries(robstrided PRIVATE robstride::config robstride::core robstride::sim robstride::can CLI11::CLI11
  fmt::fmt robstride_project_options)
