# SPDX-License-Identifier: Apache-2.0
# DDS Security keystores: keys, certificates, signed governance and
# permissions (OpenSSL), and the checks that name what is wrong with them.
# Used by robstrided (--check, start-up) and robstridectl (security ...).
find_package(OpenSSL REQUIRED)
add_library(robstride_security
  src/certificates.cpp
  src/documents.cpp
  src/identity.cpp
  src/keystore.cpp
  src/security_check.cpp
  src/smime.cpp)
robstride_sdk_library(robstride_security)
target_link_libraries(robstride_security PUBLIC robstride::dds
  PRIVATE OpenSSL::Crypto fmt::fmt $<BUILD_INTERFACE:robstride_project_options>)
