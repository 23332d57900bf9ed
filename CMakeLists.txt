cmake_minimum_required(VERSION 3.25)
project(stewart VERSION 0.1.0 LANGUAGES C CXX ASM)

# Which board this tree builds for. The toolchain files set it; a native build is the host.
set(STEWART_TARGET "host" CACHE STRING "host | armhf | zynq | myrio")
set_property(CACHE STEWART_TARGET PROPERTY STRINGS host armhf zynq myrio)
option(STEWART_WERROR "Treat compiler warnings in project code as errors" OFF)
# Test names start with it, so that `make test` can run every build's tests in one ctest
# invocation (build/all) and a failure says which build it came from.
set(STEWART_BUILD_NAME "${STEWART_TARGET}" CACHE STRING "name of this build (the preset)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The Python package (python/: a module over the station's link code) on the host. Its
# native part is a shared object, so everything it links is compiled position-independent.
option(STEWART_PYTHON "Build the Python package (python/stewart) on the host" ON)
if(STEWART_PYTHON AND STEWART_TARGET STREQUAL "host")
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_program(STEWART_CCACHE ccache)
# Not for the bare-metal images: a cache hit returns the object without the call graph
# (-fcallgraph-info) that tools/image_budget.py bounds the stacks with.
if(STEWART_CCACHE AND NOT STEWART_TARGET STREQUAL "zynq")
  set(CMAKE_C_COMPILER_LAUNCHER ${STEWART_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${STEWART_CCACHE})
endif()

# The Zynq runs its tick's path from the OCM (bsp/zynq/zynq.ld): its code and data carry
# sections of their own (firmware/runtime/tick_path.hpp).
if(STEWART_TARGET STREQUAL "zynq")
  add_compile_definitions(STEWART_TICK_SECTIONS)
endif()

# The warning set every file of ours compiles cleanly with (fixedpoint, firmware, bsp, tests).
add_library(stewart_warnings INTERFACE)
target_compile_options(stewart_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:C,CXX>:-Wall -Wextra -Wconversion -Wshadow>
  # GCC's note that the ARM calling convention for small structs changed in GCC 7.1: every
  # object here is built by one compiler, so it tells nothing.
  $<$<AND:$<STREQUAL:${CMAKE_SYSTEM_PROCESSOR},arm>,$<COMPILE_LANGUAGE:C,CXX>>:-Wno-psabi>
  $<$<AND:$<BOOL:${STEWART_WERROR}>,$<COMPILE_LANGUAGE:C,CXX>>:-Werror>)

# Firmware code is built the way the bare-metal target needs it, on every target, so that a
# construct the board cannot take fails on the host first.
add_library(stewart_firmware_flags INTERFACE)
target_compile_options(stewart_firmware_flags INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
target_link_libraries(stewart_firmware_flags INTERFACE stewart_warnings)

# Every build has tests: unit suites on host and armhf, image checks on zynq and myrio
# (bsp/<board>/CMakeLists.txt), fuzz targets in the fuzz build.
enable_testing()

add_subdirectory(fixedpoint)
add_subdirectory(firmware)
option(STEWART_FUZZ "Build only the libFuzzer targets (clang, preset fuzz)" OFF)
if(STEWART_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(bsp)
# The operator's side only (preset `station`): what a lab PC next to the board needs, built
# and tested without the simulator's packages (ODE, QEMU, Verilator).
option(STEWART_STATION_ONLY "Build the operator's side (station/) without the simulator" OFF)
if(STEWART_TARGET STREQUAL "host")
  # Debian's header-only libraries of the host programs (toolchain/deps.sh), found here so
  # that the station and the simulator both see them: CLI11, nlohmann-json, and Boost.Beast
  # for the Foxglove WebSocket and the HMI's server.
  find_package(Threads REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  find_package(Boost 1.74 REQUIRED)
  add_subdirectory(station)
  if(NOT STEWART_STATION_ONLY)
    add_subdirectory(host_sim)
  endif()
  if(STEWART_PYTHON)
    add_subdirectory(python)
  endif()
endif()
if(STEWART_TARGET STREQUAL "host" OR STEWART_TARGET STREQUAL "armhf")
  add_subdirectory(tests)
endif()
