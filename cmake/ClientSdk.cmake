# SPDX-License-Identifier: Apache-2.0
# The C++ client SDK: lib/client and every library its headers include, as static libraries
# with their headers and a CMake package (find_package(robstride_client), target
# robstride::client). Installed only on request, `cmake --install BUILD --component dev`: the
# default install and the .deb hold the daemon and its tools.
include(GNUInstallDirs)

# Called in a library's directory, after its add_library(robstride_NAME ...): the alias
# robstride::NAME (the name inside the tree and in the installed package alike), its include/
# tree as the public include directory, and the library in the SDK. Position-independent, so
# that a user may link it into a shared object (a ros2_control plugin).
function(robstride_sdk_library target)
  string(REGEX REPLACE "^robstride_" "" name ${target})
  add_library(robstride::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    set(scope PUBLIC)
    if(type STREQUAL "INTERFACE_LIBRARY")
      set(scope INTERFACE)
    endif()
    target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev EXCLUDE_FROM_ALL)
  endif()
  set_property(GLOBAL APPEND PROPERTY ROBSTRIDE_SDK_TARGETS ${target})
endfunction()

# Called once, after the last SDK library: the install rules of the libraries and the package.
function(robstride_install_sdk)
  get_property(targets GLOBAL PROPERTY ROBSTRIDE_SDK_TARGETS)
  set(package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/robstride_client)
  install(TARGETS ${targets} EXPORT robstride_client_targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev EXCLUDE_FROM_ALL
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT robstride_client_targets NAMESPACE robstride:: DESTINATION ${package_dir}
    FILE robstride_client-targets.cmake COMPONENT dev EXCLUDE_FROM_ALL)
  include(CMakePackageConfigHelpers)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/robstride_client-config.cmake.in
    ${PROJECT_BINARY_DIR}/sdk/robstride_client-config.cmake INSTALL_DESTINATION ${package_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/sdk/robstride_client-config-version.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/sdk/robstride_client-config.cmake
    ${PROJECT_BINARY_DIR}/sdk/robstride_client-config-version.cmake
    DESTINATION ${package_dir} COMPONENT dev EXCLUDE_FROM_ALL)
endfunction()
