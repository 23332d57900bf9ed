add_executable(protocol_tests crc16_test.cpp hfi_a9_test.cpp witmotion_test.cpp link_frame_test.cpp pil_frames_test.cpp
               link_messages_test.cpp)
target_link_libraries(protocol_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.protocol COMMAND protocol_tests)
