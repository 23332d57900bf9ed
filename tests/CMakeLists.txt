# GoogleTest: Debian's prebuilt library on the host, its sources (also from Debian's
# googletest package) for a cross build.
if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  find_package(Threads REQUIRED)
  set(STEWART_GTEST_LIBS gtest Threads::Threads)
  set(STEWART_GTEST_MAIN gtest_main)
else()
  find_package(GTest REQUIRED)
  set(STEWART_GTEST_LIBS GTest::gtest)
  set(STEWART_GTEST_MAIN GTest::gtest_main)
endif()

set(STEWART_TEST_PREFIX "${STEWART_BUILD_NAME}")

# The optimisation levels the cross-architecture checks run at: bit-exactness must not
# depend on what the optimiser does.
if(STEWART_TARGET STREQUAL "armhf")
  set(STEWART_TEST_OPT_LEVELS O0 O2)
else()
  set(STEWART_TEST_OPT_LEVELS O2)
endif()

add_subdirectory(fixedpoint)
add_subdirectory(golden)
add_subdirectory(firmware)
