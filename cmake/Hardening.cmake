# SPDX-License-Identifier: Apache-2.0
# Release builds carry Debian's hardening flags, as dpkg-buildflags gives them with
# hardening=+all (stack protector, _FORTIFY_SOURCE, format security, RELRO and BIND_NOW), so
# the .deb's binaries are hardened like Debian's own. Its -g, -O and -ffile-prefix-map are left
# out: the build type chooses the first two, and a path in the flags defeats ccache in another
# clone. Sanitizer and fuzz builds are Debug or instrumented and keep their own flags.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND ROBSTRIDE_SANITIZE STREQUAL "" AND NOT ROBSTRIDE_FUZZ)
  find_program(ROBSTRIDE_DPKG_BUILDFLAGS dpkg-buildflags)
  if(ROBSTRIDE_DPKG_BUILDFLAGS)
    foreach(kind CPPFLAGS CFLAGS CXXFLAGS LDFLAGS)
      execute_process(
        COMMAND ${CMAKE_COMMAND} -E env DEB_BUILD_MAINT_OPTIONS=hardening=+all ${ROBSTRIDE_DPKG_BUILDFLAGS} --get ${kind}
        OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
      separate_arguments(flags UNIX_COMMAND "${flags}")
      list(FILTER flags EXCLUDE REGEX "^(-g.*|-O.*|-ffile-prefix-map=.*|-fdebug-prefix-map=.*)$")
      set(robstride_hardening_${kind} ${flags})
    endforeach()
    add_compile_options(${robstride_hardening_CPPFLAGS})
    foreach(flag IN LISTS robstride_hardening_CFLAGS)
      add_compile_options($<$<COMPILE_LANGUAGE:C>:${flag}>)
    endforeach()
    foreach(flag IN LISTS robstride_hardening_CXXFLAGS)
      add_compile_options($<$<COMPILE_LANGUAGE:CXX>:${flag}>)
    endforeach()
    add_link_options(${robstride_hardening_LDFLAGS})
  else()
    message(STATUS "Release build without hardening flags: dpkg-buildflags not found (apt-get install dpkg-dev)")
  endif()
endif()
