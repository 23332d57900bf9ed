add_executable(control_tests lqr_test.cpp reference_test.cpp fl_lqr_test.cpp closed_loop_test.cpp
                             controller_table_test.cpp pid_controller_test.cpp smc_controller_test.cpp
                             linearised_test.cpp)
target_link_libraries(control_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.control COMMAND control_tests)
