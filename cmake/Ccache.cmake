# SPDX-License-Identifier: Apache-2.0
# Every build tree compiles through ccache when it is installed: CI builds five trees from
# a fresh clone each time, and a change touches a few files. The cache lives where ccache
# keeps it by default ($HOME/.cache/ccache); an empty one only costs the first build.
set(ROBSTRIDE_CCACHE AUTO CACHE STRING "Compile through ccache: AUTO (when found), ON (required) or OFF")
set_property(CACHE ROBSTRIDE_CCACHE PROPERTY STRINGS AUTO ON OFF)
if(NOT ROBSTRIDE_CCACHE MATCHES "^(AUTO|ON|OFF)$")
  message(FATAL_ERROR "ROBSTRIDE_CCACHE is '${ROBSTRIDE_CCACHE}'; give AUTO, ON or OFF")
endif()

if(NOT ROBSTRIDE_CCACHE STREQUAL "OFF")
  find_program(ROBSTRIDE_CCACHE_PROGRAM ccache)
  if(ROBSTRIDE_CCACHE_PROGRAM)
    # Paths under the checkout are hashed relative to it, and the build directory is left
    # out of the hash, so a clone elsewhere (CI's) hits what another clone compiled.
    set(robstride_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
                           ${ROBSTRIDE_CCACHE_PROGRAM})
    set(CMAKE_C_COMPILER_LAUNCHER ${robstride_launcher})
    set(CMAKE_CXX_COMPILER_LAUNCHER ${robstride_launcher})
  elseif(ROBSTRIDE_CCACHE STREQUAL "ON")
    message(FATAL_ERROR "ROBSTRIDE_CCACHE=ON but ccache is not installed: apt-get install ccache")
  endif()
endif()
