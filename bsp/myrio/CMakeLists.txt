add_executable(stewart_fw main.cpp)
target_link_libraries(stewart_fw PRIVATE stewart_firmware stewart_warnings)
stewart_golden_definition(stewart_fw)

# The ARM Linux binary runs under qemu-arm on Debian's armel sysroot (the toolchain's
# emulator setting) and must pass its self test there.
add_test(NAME ${STEWART_BUILD_NAME}.qemu_arm_selftest COMMAND stewart_fw --selftest)
set_tests_properties(${STEWART_BUILD_NAME}.qemu_arm_selftest PROPERTIES PASS_REGULAR_EXPRESSION "pi_trace .*selftest=pass.*slow_loop .*selftest=pass")
