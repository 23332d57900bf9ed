add_executable(protocol_tests crc16_test.cpp hfi_a9_test.cpp witmotion_test.cpp link_frame_test.cpp pil_frames_test.cpp
               link_messages_test.cpp link_layout_test.cpp sha256_test.cpp signed_command_test.cpp)
target_link_libraries(protocol_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.protocol COMMAND protocol_tests)
# Our SHA-256 and HMAC against OpenSSL's (a host library; the images carry only ours).
if(STEWART_TARGET STREQUAL "host")
  find_package(OpenSSL REQUIRED)
  add_executable(protocol_openssl_tests sha256_openssl_test.cpp)
  target_link_libraries(protocol_openssl_tests PRIVATE stewart_firmware stewart_warnings OpenSSL::Crypto
                        ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
  add_test(NAME ${STEWART_TEST_PREFIX}.protocol_openssl COMMAND protocol_openssl_tests)
endif()
