# SPDX-License-Identifier: Apache-2.0
robstride_add_test_binary(protocol_tests LABEL unit
  SOURCES
    faults_test.cpp
    golden_vectors_test.cpp
    identifier_test.cpp
    malformed_input_test.cpp
    mit_bridge_test.cpp
    mit_codec_test.cpp
    models_test.cpp
    parameters_test.cpp
    roundtrip_test.cpp
    scaling_test.cpp
  LIBS robstride::protocol)
