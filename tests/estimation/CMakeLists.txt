add_executable(estimation_tests ekf_test.cpp complementary_estimator_test.cpp estimator_table_test.cpp)
target_link_libraries(estimation_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.estimation COMMAND estimation_tests)
