# SPDX-License-Identifier: Apache-2.0
# The installed tree as released, robstride-web included: only a build with it checks the install.
if(TARGET robstride-web)
  add_test(NAME "install: cmake --install into a DESTDIR, checked file by file"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_INSTALL_PREFIX}
      ${CMAKE_INSTALL_FULL_SYSCONFDIR})
  set_tests_properties("install: cmake --install into a DESTDIR, checked file by file" PROPERTIES LABELS packaging)
endif()

robstride_label_script_tests()
