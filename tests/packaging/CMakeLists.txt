# SPDX-License-Identifier: Apache-2.0
# The installed tree as released, robstride-web included: only a build with it checks the install.
if(TARGET robstride-web)
  add_test(NAME "install: cmake --install into a DESTDIR, checked file by file"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_INSTALL_PREFIX}
      ${CMAKE_INSTALL_FULL_SYSCONFDIR})
  set_tests_properties("install: cmake --install into a DESTDIR, checked file by file" PROPERTIES LABELS packaging)
endif()

add_test(NAME "client SDK: installed with --component dev, found by find_package from another project, run"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client_sdk_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_INSTALL_PREFIX}
    $<TARGET_FILE:robstrided> ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_GENERATOR})
set_tests_properties("client SDK: installed with --component dev, found by find_package from another project, run"
  PROPERTIES LABELS packaging)

robstride_label_script_tests()
