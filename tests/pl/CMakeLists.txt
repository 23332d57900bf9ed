# The PL I/O block's RTL (bsp/zynq/pl): a Verilator testbench, clock by clock, and a Yosys
# synthesis for the xc7z010 (tools/pl_synth.sh). Only in the plain host preset: the RTL is
# the same for every preset, and the sanitizers have nothing to add to it.
find_program(STEWART_VERILATOR verilator)
find_program(STEWART_YOSYS yosys)
if(NOT STEWART_VERILATOR OR NOT STEWART_YOSYS)
  message(FATAL_ERROR "verilator and yosys are needed for the PL tests: run toolchain/deps.sh")
endif()

set(pl_dir ${PROJECT_SOURCE_DIR}/bsp/zynq/pl)
set(pl_sources ${pl_dir}/pl_io.v ${pl_dir}/pl_io_pwm.v ${pl_dir}/pl_io_adc.v ${pl_dir}/pl_io_watchdog.v)
set(pl_obj ${CMAKE_CURRENT_BINARY_DIR}/verilated)
# -Wall: every Verilator lint warning fails the build.
add_custom_command(
  OUTPUT ${pl_obj}/pl_io_tb
  COMMAND ${STEWART_VERILATOR} --cc --exe --build -j 2 -O2 -Wall -I${pl_dir} --top-module pl_io
          ${pl_dir}/pl_io.v ${CMAKE_CURRENT_SOURCE_DIR}/pl_io_tb.cpp -Mdir ${pl_obj} -o pl_io_tb
  DEPENDS ${pl_sources} ${CMAKE_CURRENT_SOURCE_DIR}/pl_io_tb.cpp
  COMMENT "Verilating the PL I/O block and its testbench"
  VERBATIM)
add_custom_target(pl_io_tb ALL DEPENDS ${pl_obj}/pl_io_tb)

add_test(NAME ${STEWART_TEST_PREFIX}.pl_io_rtl COMMAND ${pl_obj}/pl_io_tb)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_io_synth
         COMMAND ${PROJECT_SOURCE_DIR}/tools/pl_synth.sh ${CMAKE_CURRENT_BINARY_DIR}/synth)
