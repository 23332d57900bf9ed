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

# The fast-loop golden vectors' file format, read by this check and by the RTL testbenches
# (tests/pl): one reader, so that they cannot disagree on what the file says.
add_library(stewart_fastloop_vector_file STATIC fastloop_vector_file.cpp)
target_include_directories(stewart_fastloop_vector_file PUBLIC ${PROJECT_SOURCE_DIR}/tests
                                                               ${PROJECT_SOURCE_DIR}/firmware)
target_link_libraries(stewart_fastloop_vector_file PUBLIC fixedpoint PRIVATE stewart_warnings)

# The fast-loop golden vectors (tests/golden/fastloop_vectors.txt) replayed bit for bit.
stewart_golden_program(fastloop_vectors fastloop_vectors_main.cpp fastloop/fast_loop.cpp
                       fastloop_golden_vectors --check ${CMAKE_CURRENT_SOURCE_DIR}/fastloop_vectors.txt)
foreach(opt IN LISTS STEWART_TEST_OPT_LEVELS)
  stewart_opt_names(${opt} _tag _suffix)
  target_link_libraries(fastloop_vectors${_tag} PRIVATE stewart_fastloop_vector_file)
endforeach()

# What the reader says of a file that is not a golden-vector file, or that differs: the
# error names the file, the line and what is wrong, and the check fails.
foreach(bad IN ITEMS truncated:malformed\ outputs adc_out_of_range:malformed\ inputs
                     differs:scenario\ 0\ tick\ 0\ differs)
  string(REPLACE ":" ";" bad ${bad})
  list(GET bad 0 file)
  list(GET bad 1 says)
  list(GET STEWART_TEST_OPT_LEVELS 0 opt)
  stewart_opt_names(${opt} _tag _suffix)
  add_test(NAME ${STEWART_TEST_PREFIX}.fastloop_golden_vectors_refuses_${file}
           COMMAND fastloop_vectors${_tag} --check ${CMAKE_CURRENT_SOURCE_DIR}/bad/${file}.txt)
  set_tests_properties(${STEWART_TEST_PREFIX}.fastloop_golden_vectors_refuses_${file} PROPERTIES
                       PASS_REGULAR_EXPRESSION "${file}.txt:?[0-9]*: ${says}" WILL_FAIL FALSE)
endforeach()
