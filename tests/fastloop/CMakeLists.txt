add_executable(fastloop_tests fast_loop_test.cpp ranges_test.cpp)
target_link_libraries(fastloop_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
# The signal-table test reads the header it checks.
target_compile_definitions(fastloop_tests PRIVATE STEWART_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME ${STEWART_TEST_PREFIX}.fastloop COMMAND fastloop_tests)
