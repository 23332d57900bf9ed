add_executable(model_tests kinematics_test.cpp frames_test.cpp forward_kinematics_test.cpp dynamics_test.cpp linalg_test.cpp)
target_link_libraries(model_tests PRIVATE stewart_test_support stewart_firmware stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.model COMMAND model_tests)
