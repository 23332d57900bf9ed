# The firmware core: pure C++17 on fixedpoint (and later Eigen), no OS and no I/O.
add_library(stewart_firmware STATIC
  fastloop/pi_trace.cpp)
target_include_directories(stewart_firmware PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stewart_firmware PUBLIC fixedpoint PRIVATE stewart_firmware_flags)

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
