# The PI golden trace: the same program on every architecture and optimisation level must
# print the committed CRC (tests/golden/pi_trace.txt, written by `make golden`).
foreach(opt IN LISTS STEWART_TEST_OPT_LEVELS)
  stewart_opt_names(${opt} _tag suffix)
  set(exe pi_trace${_tag})
  # The trace source is compiled into the program itself so that it gets this level too.
  add_executable(${exe} pi_trace_main.cpp ${PROJECT_SOURCE_DIR}/firmware/fastloop/pi_trace.cpp)
  stewart_opt_flags(${exe} ${opt})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
  target_link_libraries(${exe} PRIVATE fixedpoint stewart_firmware_flags)
  add_test(NAME ${STEWART_TEST_PREFIX}.pi_trace_golden${suffix}
           COMMAND ${exe} --expect ${STEWART_PI_TRACE_CRC32})
endforeach()

# The fast-loop golden vectors (tests/golden/fastloop_vectors.txt, written by `make golden`)
# replayed bit for bit at every optimisation level, on every architecture the tests run on.
set(STEWART_FASTLOOP_VECTORS ${CMAKE_CURRENT_SOURCE_DIR}/fastloop_vectors.txt)
foreach(opt IN LISTS STEWART_TEST_OPT_LEVELS)
  stewart_opt_names(${opt} _tag suffix)
  set(exe fastloop_vectors${_tag})
  add_executable(${exe} fastloop_vectors_main.cpp ${PROJECT_SOURCE_DIR}/firmware/fastloop/fast_loop.cpp)
  stewart_opt_flags(${exe} ${opt})
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
  target_link_libraries(${exe} PRIVATE fixedpoint stewart_firmware_flags stewart_warnings)
  add_test(NAME ${STEWART_TEST_PREFIX}.fastloop_golden_vectors${suffix}
           COMMAND ${exe} --check ${STEWART_FASTLOOP_VECTORS})
endforeach()
