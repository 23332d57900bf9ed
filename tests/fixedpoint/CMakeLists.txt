set(_sources
  main.cpp
  examples_test.cpp
  convert_test.cpp
  arithmetic_test.cpp
  from_double_test.cpp
  control_test.cpp)

foreach(opt IN LISTS STEWART_TEST_OPT_LEVELS)
  stewart_opt_names(${opt} _tag suffix)
  set(exe fixedpoint_tests${_tag})
  add_executable(${exe} ${_sources})
  stewart_opt_flags(${exe} ${opt})
  target_link_libraries(${exe} PRIVATE fixedpoint stewart_warnings ${STEWART_GTEST_LIBS})
  # One process for the whole suite, so it can count and report every check it made.
  add_test(NAME ${STEWART_TEST_PREFIX}.fixedpoint${suffix} COMMAND ${exe})
endforeach()
