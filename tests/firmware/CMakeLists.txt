add_executable(firmware_tests crc32_test.cpp pi_trace_test.cpp selftest_test.cpp)
target_link_libraries(firmware_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
target_compile_definitions(firmware_tests PRIVATE STEWART_PI_TRACE_GOLDEN_TEXT="${STEWART_PI_TRACE_CRC32}")
add_test(NAME ${STEWART_TEST_PREFIX}.firmware COMMAND firmware_tests)
