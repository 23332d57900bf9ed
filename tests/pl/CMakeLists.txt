# The PL I/O block's RTL (bsp/zynq/pl): a Verilator testbench, clock by clock, and a Yosys
# synthesis for the xc7z010 (tools/pl_synth.sh). Only in the plain host preset: the RTL is
# the same for every preset, and the sanitizers have nothing to add to it.
find_program(STEWART_VERILATOR verilator)
find_program(STEWART_YOSYS yosys)
if(NOT STEWART_VERILATOR OR NOT STEWART_YOSYS)
  message(FATAL_ERROR "verilator and yosys are needed for the PL tests: run toolchain/deps.sh")
endif()

set(pl_dir ${PROJECT_SOURCE_DIR}/bsp/zynq/pl)
# The testbench compiles the image's fabric stepper (bsp/zynq/pl_fast_loop.hpp) and the
# C++ fast loop it is checked against. Verilator's -Wall: every lint warning fails the build.
# (Not stewart_warnings: the Verilated sources are in this target too.)
add_executable(pl_io_tb pl_io_tb.cpp)
target_include_directories(pl_io_tb PRIVATE ${PROJECT_SOURCE_DIR}/bsp/zynq)
target_link_libraries(pl_io_tb PRIVATE stewart_firmware)
verilate(pl_io_tb SOURCES ${pl_dir}/pl_io.v INCLUDE_DIRS ${pl_dir} TOP_MODULE pl_io
         VERILATOR_ARGS -Wall -O2)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_io_rtl COMMAND pl_io_tb)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_io_synth
         COMMAND ${PROJECT_SOURCE_DIR}/tools/pl_synth.sh ${CMAKE_CURRENT_BINARY_DIR}/synth)

# The fast loop in the fabric against the C++ step it must equal bit for bit: the golden
# vectors and a random walk of 10^6 ticks (about 15 s), against the firmware's own
# fast_step_built_in.
# host_sim's stewart_rtl is the Verilated block (the same model stewart_sim --fastloop rtl
# steps).
add_executable(pl_fastloop_tb pl_fastloop_tb.cpp)
target_link_libraries(pl_fastloop_tb PRIVATE stewart_rtl stewart_fastloop_vector_file stewart_warnings)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_fastloop_rtl
         COMMAND pl_fastloop_tb ${PROJECT_SOURCE_DIR}/tests/golden/fastloop_vectors.txt 1000000)

# The RTL's compiled-in configuration is generated from kFastConfig (make golden): the test
# fails when firmware/params changed and the .vh was not regenerated.
add_executable(pl_fastloop_params pl_fastloop_params_main.cpp)
target_include_directories(pl_fastloop_params PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(pl_fastloop_params PRIVATE fixedpoint stewart_warnings)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_fastloop_params
         COMMAND pl_fastloop_params --check ${pl_dir}/pl_fastloop_params.vh)

# The Zybo Z7-10 pin constraints of the Vivado build (bsp/zynq/pl/vivado) cover every pin of
# the block once, on the Pmod pins they name.
add_test(NAME ${STEWART_TEST_PREFIX}.pl_zybo_pins
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_xdc.py ${pl_dir}/pl_io.v
                 ${pl_dir}/vivado/zybo_z7_10.xdc)

# The same testbench on a synthesised netlist: Yosys's reading of pl_fastloop.v, its
# coarse optimisations, memory mapping and mapping to single-bit gates, Verilated at gate
# level against the C++ step. A synthesis that read a width or a sign differently from
# Verilator would fail here and not in host.pl_fastloop_rtl. Not `synth` itself: its
# `opt -full` gives a netlist that does not reproduce the RTL under Verilator (docs/pl_io.md,
# "What has and has not been run"). The golden vectors and a walk of 2,000 ticks: the
# gate-level model is ~50 times slower.
set(fl_netlist ${CMAKE_CURRENT_BINARY_DIR}/pl_fastloop_netlist.v)
add_custom_command(
  OUTPUT ${fl_netlist}
  COMMAND ${STEWART_YOSYS} -q -p "read_verilog -I${pl_dir} ${pl_dir}/pl_fastloop.v$<SEMICOLON> hierarchy -top pl_fastloop$<SEMICOLON> proc$<SEMICOLON> flatten$<SEMICOLON> opt$<SEMICOLON> wreduce$<SEMICOLON> alumacc$<SEMICOLON> share$<SEMICOLON> opt$<SEMICOLON> memory$<SEMICOLON> opt$<SEMICOLON> techmap$<SEMICOLON> opt -fast$<SEMICOLON> write_verilog -noattr ${fl_netlist}"
  DEPENDS ${pl_dir}/pl_fastloop.v ${pl_dir}/pl_fastloop_params.vh
  COMMENT "Synthesising pl_fastloop.v to a gate-level netlist (Yosys)"
  VERBATIM)
# verilate() needs its sources when CMake configures; the netlist is made at build time, so
# Verilator builds this testbench itself.
set(fl_netlist_obj ${CMAKE_CURRENT_BINARY_DIR}/verilated_netlist)
set(fl_netlist_cpp ${CMAKE_CURRENT_SOURCE_DIR}/pl_fastloop_tb.cpp ${PROJECT_SOURCE_DIR}/host_sim/rtl/pl_fastloop_model.cpp
                   ${PROJECT_SOURCE_DIR}/tests/golden/fastloop_vector_file.cpp
                   ${PROJECT_SOURCE_DIR}/firmware/fastloop/fast_loop.cpp
                   ${PROJECT_SOURCE_DIR}/firmware/fastloop/fast_loop_built_in.cpp)
add_custom_command(
  OUTPUT ${fl_netlist_obj}/pl_fastloop_netlist_tb
  COMMAND ${STEWART_VERILATOR} --cc --exe --build -j 2 -O1 -Wno-fatal -Wno-lint -Wno-style --top-module pl_fastloop
          ${fl_netlist} ${fl_netlist_cpp}
          -CFLAGS "-std=c++17 -O2 -I${PROJECT_SOURCE_DIR}/firmware -I${PROJECT_SOURCE_DIR}/fixedpoint/include -I${PROJECT_SOURCE_DIR}/host_sim -I${PROJECT_SOURCE_DIR}/tests"
          -Mdir ${fl_netlist_obj} -o pl_fastloop_netlist_tb
  DEPENDS ${fl_netlist} ${fl_netlist_cpp} ${PROJECT_SOURCE_DIR}/host_sim/rtl/pl_fastloop_model.hpp
          ${PROJECT_SOURCE_DIR}/tests/golden/fastloop_vector_file.hpp
  COMMENT "Verilating the fast loop's netlist and its testbench"
  VERBATIM)
add_custom_target(pl_fastloop_netlist_tb ALL DEPENDS ${fl_netlist_obj}/pl_fastloop_netlist_tb)
add_test(NAME ${STEWART_TEST_PREFIX}.pl_fastloop_netlist
         COMMAND ${fl_netlist_obj}/pl_fastloop_netlist_tb ${PROJECT_SOURCE_DIR}/tests/golden/fastloop_vectors.txt 2000)
