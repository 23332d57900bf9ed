# Golden programs: built once per optimisation level of this build (the firmware sources
# they check are compiled into them, so they get that level too), each run as a test that
# compares with a committed file written by `make golden`. Bit-exactness must hold on
# every architecture and at every level.
#   stewart_golden_program(NAME MAIN FIRMWARE_SOURCE TEST_NAME ARGS...)
function(stewart_golden_program name main firmware_source test_name)
  foreach(opt IN LISTS STEWART_TEST_OPT_LEVELS)
    stewart_opt_names(${opt} _tag suffix)
    set(exe ${name}${_tag})
    add_executable(${exe} ${main} ${PROJECT_SOURCE_DIR}/firmware/${firmware_source})
    stewart_opt_flags(${exe} ${opt})
    target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
    target_link_libraries(${exe} PRIVATE fixedpoint stewart_firmware_flags stewart_warnings)
    add_test(NAME ${STEWART_TEST_PREFIX}.${test_name}${suffix} COMMAND ${exe} ${ARGN})
  endforeach()
endfunction()

# The PI golden trace must print the committed CRC (tests/golden/pi_trace.txt).
stewart_golden_program(pi_trace pi_trace_main.cpp fastloop/pi_trace.cpp pi_trace_golden
                       --expect ${STEWART_PI_TRACE_CRC32})

# The fast-loop golden vectors (tests/golden/fastloop_vectors.txt) replayed bit for bit.
stewart_golden_program(fastloop_vectors fastloop_vectors_main.cpp fastloop/fast_loop.cpp
                       fastloop_golden_vectors --check ${CMAKE_CURRENT_SOURCE_DIR}/fastloop_vectors.txt)
