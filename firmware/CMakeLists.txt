# The firmware core: pure C++17 on fixedpoint and Eigen, no OS and no I/O.

# Eigen is header-only: Debian's copy serves every target, cross builds included.
find_path(STEWART_EIGEN_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH
          REQUIRED)
add_library(stewart_eigen INTERFACE)
target_include_directories(stewart_eigen SYSTEM INTERFACE ${STEWART_EIGEN_INCLUDE_DIR})
# On ARMv7 NEON has no double-precision SIMD, so vectorisation would only add alignment
# demands on a bare-metal stack without speeding anything up (and it must be the same in
# every translation unit, hence INTERFACE). On the boards Eigen must never allocate.
# Every matrix here is at most 24 x 24: products of that size go through Eigen's coefficient
# loops instead of its cache-blocked GEMM, whose (unused) heap fallback would otherwise be
# linked into the images. Same value everywhere, so host and targets run the same code.
target_compile_definitions(stewart_eigen INTERFACE EIGEN_CACHEFRIENDLY_PRODUCT_THRESHOLD=64
  $<$<NOT:$<STREQUAL:${STEWART_TARGET},host>>:EIGEN_DONT_VECTORIZE EIGEN_NO_MALLOC>)

add_library(stewart_firmware STATIC
  params/profiles.cpp
  params/param_table.cpp
  model/geometry.cpp
  model/kinematics.cpp
  model/forward_kinematics.cpp
  model/dynamics.cpp
  model/frames.cpp
  control/lqr.cpp
  control/fl_lqr.cpp
  control/reference.cpp
  control/actuator_map.cpp
  estimation/ekf.cpp
  estimation/estimators/complementary_estimator.cpp
  runtime/selftest.cpp
  runtime/faults.cpp
  runtime/command_check.cpp
  runtime/workspace_query.cpp
  runtime/offboard.cpp
  runtime/param_store.cpp
  runtime/param_service.cpp
  runtime/save_request.cpp
  runtime/calibration_routine.cpp
  runtime/slot_store.cpp
  runtime/firmware.cpp
  protocol/hfi_a9.cpp
  protocol/witmotion.cpp
  protocol/link_frame.cpp
  protocol/pil_frames.cpp
  protocol/link_messages.cpp
  protocol/sha256.cpp
  protocol/signed_command.cpp
  fastloop/pi_trace.cpp
  fastloop/fast_loop.cpp
  fastloop/fast_loop_built_in.cpp)
target_include_directories(stewart_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_firmware PUBLIC fixedpoint stewart_eigen PRIVATE stewart_firmware_flags)
# Firmware has no stream I/O; tests may print matrices.
target_compile_definitions(stewart_firmware PRIVATE EIGEN_NO_IO)

# The golden CRC of the PI trace (tests/golden/pi_trace.txt, written by `make golden`),
# for the tests and for images that check their arithmetic at boot.
set(STEWART_PI_TRACE_GOLDEN ${PROJECT_SOURCE_DIR}/tests/golden/pi_trace.txt)
set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${STEWART_PI_TRACE_GOLDEN})
set(_crc "")
if(EXISTS ${STEWART_PI_TRACE_GOLDEN})
  file(STRINGS ${STEWART_PI_TRACE_GOLDEN} _golden REGEX "crc32=0x[0-9a-f]+")
  string(REGEX MATCH "crc32=0x([0-9a-f]+)" _m "${_golden}")
  set(_crc "${CMAKE_MATCH_1}")
endif()
if(NOT _crc)
  # The golden tests then fail and say so; `make golden` writes the file from the host build.
  message(WARNING "no crc32=0x... line in ${STEWART_PI_TRACE_GOLDEN}: run `make golden`")
  set(_crc "missing")
endif()
set(STEWART_PI_TRACE_CRC32 "${_crc}" CACHE INTERNAL "golden PI trace CRC-32")

# Compiles the golden CRC into a target (0 when the golden file is missing, so the
# self test reports a failure instead of the build stopping).
function(stewart_golden_definition target)
  if(STEWART_PI_TRACE_CRC32 STREQUAL "missing")
    target_compile_definitions(${target} PRIVATE STEWART_PI_TRACE_GOLDEN=0U)
  else()
    target_compile_definitions(${target} PRIVATE STEWART_PI_TRACE_GOLDEN=0x${STEWART_PI_TRACE_CRC32}U)
  endif()
endfunction()

# No firmware object may reference an allocator, on any target (the images are checked as
# a whole in bsp/). Sanitizer builds are left out: their instrumentation calls free itself.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME ${STEWART_BUILD_NAME}.firmware_library_has_no_heap
           COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:stewart_firmware> -DNM=${CMAKE_NM}
                   -P ${PROJECT_SOURCE_DIR}/tests/images/check_no_heap.cmake)
endif()
