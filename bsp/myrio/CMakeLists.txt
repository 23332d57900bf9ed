add_executable(stewart_fw main.cpp board_loop.cpp bench_check.cpp myrio_io.cpp nifpga.cpp serial.cpp
               ${PROJECT_SOURCE_DIR}/bsp/posix/udp.cpp ${PROJECT_SOURCE_DIR}/bsp/posix/param_file.cpp)
target_include_directories(stewart_fw PRIVATE ${PROJECT_SOURCE_DIR}/bsp/common ${PROJECT_SOURCE_DIR}/bsp/posix)
find_package(Threads REQUIRED)
target_link_libraries(stewart_fw PRIVATE stewart_firmware stewart_warnings Threads::Threads ${CMAKE_DL_LIBS})
stewart_golden_definition(stewart_fw)

# The ARM Linux binary runs under qemu-arm on Debian's armel sysroot (the toolchain's
# emulator setting) and must pass its self test there.
add_test(NAME ${STEWART_BUILD_NAME}.qemu_arm_selftest COMMAND stewart_fw --selftest)
set_tests_properties(${STEWART_BUILD_NAME}.qemu_arm_selftest PROPERTIES PASS_REGULAR_EXPRESSION "pi_trace .*selftest=pass.*slow_loop .*selftest=pass")
# Without NI's library (this machine), the board mode must say what is missing and stop.
add_test(NAME ${STEWART_BUILD_NAME}.without_nifpga_says_so
         COMMAND sh -c "qemu-arm -L ${STEWART_MYRIO_RUNTIME} $<TARGET_FILE:stewart_fw> --imu /dev/null --lock ${CMAKE_CURRENT_BINARY_DIR}/test.lock 2>&1; test $? -eq 1")
set_tests_properties(${STEWART_BUILD_NAME}.without_nifpga_says_so PROPERTIES PASS_REGULAR_EXPRESSION "stewart_fw: FPGA: libNiFpga.so")
foreach(_bad "--frobnicate 1" "--link-port 0" "--link-peer nohost" "--pil 1.2.3.4" "--selftest --imu x" "--imu")
  string(MAKE_C_IDENTIFIER "${_bad}" _id)
  separate_arguments(_args UNIX_COMMAND "${_bad}")
  add_test(NAME ${STEWART_BUILD_NAME}.rejects${_id} COMMAND stewart_fw ${_args})
  set_tests_properties(${STEWART_BUILD_NAME}.rejects${_id} PROPERTIES WILL_FAIL TRUE)
endforeach()

# A stand-in for NI's libNiFpga.so (tests/myrio/fake_nifpga.c), with and without the two
# symbols NI's wrapper never loads, and the test that runs this binary on it under qemu-arm:
# the open sequence, the registers written against NI's offsets, --check, the stops.
foreach(_variant with_init_fini without_init_fini)
  add_library(fake_nifpga_${_variant} SHARED ${PROJECT_SOURCE_DIR}/tests/myrio/fake_nifpga.c)
  set_target_properties(fake_nifpga_${_variant} PROPERTIES OUTPUT_NAME NiFpga
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fake_nifpga/${_variant})
  target_compile_options(fake_nifpga_${_variant} PRIVATE -Wall -Wextra $<$<BOOL:${STEWART_WERROR}>:-Werror>)
  target_link_libraries(fake_nifpga_${_variant} PRIVATE Threads::Threads)
endforeach()
target_compile_definitions(fake_nifpga_with_init_fini PRIVATE FAKE_WITH_INIT_FINI=1)
add_test(NAME ${STEWART_BUILD_NAME}.fake_nifpga
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/myrio/fake_nifpga_e2e.py
                 --binary $<TARGET_FILE:stewart_fw> --runtime ${STEWART_MYRIO_RUNTIME}
                 --fakes ${CMAKE_BINARY_DIR}/fake_nifpga --stewartctl ${PROJECT_SOURCE_DIR}/build/host/bin/stewartctl)
set_tests_properties(${STEWART_BUILD_NAME}.fake_nifpga PROPERTIES TIMEOUT 600)

# Processor in the loop: this binary under qemu-arm against the host plant over UDP, run by
# the host build's test program (presets put it in build/host): SIL's trajectory bit for bit.
set(_pil_tests ${PROJECT_SOURCE_DIR}/build/host/bin/pil_tests)
add_test(NAME ${STEWART_BUILD_NAME}.pil_smoke
         COMMAND sh -c "test -x ${_pil_tests} || { echo 'build the host preset first (make test does)'; exit 1; }; exec ${_pil_tests} --gtest_filter=MyRioPil.*")
set_tests_properties(${STEWART_BUILD_NAME}.pil_smoke PROPERTIES
  ENVIRONMENT "STEWART_MYRIO_BINARY=$<TARGET_FILE:stewart_fw>" TIMEOUT 300)

# make deploy-myrio as DRY_RUN=1 prints it, and its start-up script as sh parses it.
add_test(NAME ${STEWART_BUILD_NAME}.deploy_dry_run
         COMMAND env DRY_RUN=1 HOST=myrio.local BINARY=$<TARGET_FILE:stewart_fw> bash ${PROJECT_SOURCE_DIR}/tools/deploy_myrio.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(${STEWART_BUILD_NAME}.deploy_dry_run PROPERTIES PASS_REGULAR_EXPRESSION
  "ssh admin@myrio.local mkdir -p /home/admin/stewart\nscp [^ ]*stewart_fw admin@myrio.local:/home/admin/stewart/stewart_fw\nscp tools/myrio/stewart_fw.init admin@myrio.local:/tmp/stewart_fw.init\nssh admin@myrio.local 'install -m 755 .*update-rc.d stewart_fw defaults 99 && /etc/init.d/stewart_fw restart'")
add_test(NAME ${STEWART_BUILD_NAME}.deploy_needs_host
         COMMAND sh -c "env -u HOST bash ${PROJECT_SOURCE_DIR}/tools/deploy_myrio.sh; test $? -eq 2")
add_test(NAME ${STEWART_BUILD_NAME}.init_script_parses COMMAND sh -n ${PROJECT_SOURCE_DIR}/tools/myrio/stewart_fw.init)
