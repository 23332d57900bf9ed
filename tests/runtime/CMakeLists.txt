add_executable(runtime_tests firmware_test.cpp frames_test.cpp offboard_test.cpp mailbox_test.cpp command_check_test.cpp workspace_query_test.cpp params_test.cpp
               link_security_test.cpp link_loss_test.cpp calibration_routine_test.cpp
               calibrate_test.cpp slot_store_test.cpp timing_histogram_test.cpp boot_session_test.cpp
               tx_queue_test.cpp param_service_test.cpp key_service_test.cpp)
target_link_libraries(runtime_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.runtime COMMAND runtime_tests)
