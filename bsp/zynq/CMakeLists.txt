# The Zynq images. STEWART_ZYNQ_PIL (the zynq-pil preset) builds the processor-in-the-loop
# variant instead, which talks to the host plant over UART1 in place of the PL I/O block.
option(STEWART_ZYNQ_PIL "build the processor-in-the-loop image" OFF)

# An image: the startup, boot, MMU and exception code every image shares, its own main,
# the firmware library, the linker script and a map file.
function(stewart_zynq_image name main)
  add_executable(${name} startup.S boot.cpp mmu.cpp exceptions.cpp ${main} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/zynq.ld)
  target_link_libraries(${name} PRIVATE stewart_firmware stewart_firmware_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/bsp/common)
  target_link_options(${name} PRIVATE -T ${CMAKE_CURRENT_SOURCE_DIR}/zynq.ld
                      -Wl,-Map=${CMAKE_BINARY_DIR}/bin/${name}.map)
endfunction()

if(STEWART_ZYNQ_PIL)
  stewart_zynq_image(stewart_fw_pil pil_main.cpp)
  add_test(NAME ${STEWART_BUILD_NAME}.image_has_no_heap
           COMMAND ${CMAKE_COMMAND} -DIMAGE=$<TARGET_FILE:stewart_fw_pil> -DNM=arm-none-eabi-nm
                   -P ${PROJECT_SOURCE_DIR}/tests/images/check_no_heap.cmake)
  add_test(NAME ${STEWART_BUILD_NAME}.stacks_and_ocm
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/image_budget.py ${CMAKE_BINARY_DIR} $<TARGET_FILE:stewart_fw_pil>)
  # The PIL smoke runs the host build's test program (presets put it in build/host) against
  # this image: closed-loop tracking, SIL's trajectory bit for bit, the instruction budgets.
  set(_pil_tests ${PROJECT_SOURCE_DIR}/build/host/bin/pil_tests)
  add_test(NAME ${STEWART_BUILD_NAME}.pil_smoke
           COMMAND sh -c "test -x ${_pil_tests} || { echo 'build the host preset first (make test does)'; exit 1; }; exec ${_pil_tests} --gtest_filter=PilSmoke.*:ZynqImage.*")
  set_tests_properties(${STEWART_BUILD_NAME}.pil_smoke PROPERTIES
    ENVIRONMENT "STEWART_PIL_IMAGE=$<TARGET_FILE:stewart_fw_pil>;STEWART_ZYNQ_IMAGE=${PROJECT_SOURCE_DIR}/build/zynq/bin/stewart_fw.elf"
    TIMEOUT 300)
  return()
endif()

stewart_zynq_image(stewart_fw main.cpp qspi.cpp)
stewart_golden_definition(stewart_fw)

# The image must not contain an allocator, and must boot and pass its self test in QEMU.
add_test(NAME ${STEWART_BUILD_NAME}.image_has_no_heap
         COMMAND ${CMAKE_COMMAND} -DIMAGE=$<TARGET_FILE:stewart_fw> -DNM=arm-none-eabi-nm
                 -P ${PROJECT_SOURCE_DIR}/tests/images/check_no_heap.cmake)
# Worst-case stacks (-fcallgraph-info, see the toolchain file) and the OCM.
add_test(NAME ${STEWART_BUILD_NAME}.stacks_and_ocm
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/image_budget.py ${CMAKE_BINARY_DIR} $<TARGET_FILE:stewart_fw>)
# An image booted in QEMU (tests/images/run_qemu_zynq.sh) until a line matches `until`;
# the test passes on `pass` and fails on `fail` in what it printed.
function(stewart_qemu_zynq_test name image until timeout pass fail)
  add_test(NAME ${STEWART_BUILD_NAME}.${name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/images/run_qemu_zynq.sh $<TARGET_FILE:${image}> ${timeout} "${until}")
  math(EXPR _limit "${timeout} + 20")
  set_tests_properties(${STEWART_BUILD_NAME}.${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${pass}" FAIL_REGULAR_EXPRESSION "${fail}" TIMEOUT ${_limit})
endfunction()
stewart_qemu_zynq_test(qemu_boot_selftest stewart_fw "^tick_irq " 300
  "pi_trace .*selftest=pass.*slow_loop .*selftest=pass.*tick_irq ticks=2[0-9] .*pl_io=absent fast_loop=cpu faults=0x0000003f selftest=pass"
  "selftest=FAIL")

# make flash-zynq as DRY_RUN=1 prints it: OpenOCD loads this image and resumes at its entry.
add_test(NAME ${STEWART_BUILD_NAME}.flash_dry_run
         COMMAND env DRY_RUN=1 IMAGE=$<TARGET_FILE:stewart_fw> bash ${PROJECT_SOURCE_DIR}/tools/flash_zynq.sh)
set_tests_properties(${STEWART_BUILD_NAME}.flash_dry_run PROPERTIES PASS_REGULAR_EXPRESSION
  "^openocd -f interface/ftdi/digilent-hs1.cfg -f target/zynq_7000.cfg -c init -c halt -c load_image\\\\ [^ ]*stewart_fw.elf -c verify_image\\\\ [^ ]*stewart_fw.elf -c resume\\\\ 0x[0-9a-f]+ -c shutdown")

# The exception path, in QEMU: an unmapped load must end in the report, drives off.
stewart_zynq_image(stewart_fw_fault_test fault_test_main.cpp)
stewart_qemu_zynq_test(qemu_data_abort_report stewart_fw_fault_test "^fault: " 60
  "fault_test: drives off.*fault: exception=data_abort pc=0x[0-9a-f]+ .* address=0xc0000000 status=0x[0-9a-f]+ drives=off"
  "no abort")
