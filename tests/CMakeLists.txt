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

# The optimisation levels the cross-architecture checks run at (bit-exactness must not
# depend on the optimiser); elsewhere one variant with the build type's flags.
if(STEWART_TARGET STREQUAL "armhf")
  set(STEWART_TEST_OPT_LEVELS O0 O2)
else()
  set(STEWART_TEST_OPT_LEVELS default)
endif()

# For an optimisation variant `opt`: the executable name suffix ("_O0", or "" for the
# default) and the test name suffix (".O0", or "").
function(stewart_opt_names opt exe_suffix_var test_suffix_var)
  if(opt STREQUAL "default")
    set(${exe_suffix_var} "" PARENT_SCOPE)
    set(${test_suffix_var} "" PARENT_SCOPE)
  else()
    set(${exe_suffix_var} "_${opt}" PARENT_SCOPE)
    set(${test_suffix_var} ".${opt}" PARENT_SCOPE)
  endif()
endfunction()
# Adds the optimisation flag of variant `opt` to a target (none for the default).
function(stewart_opt_flags target opt)
  if(NOT opt STREQUAL "default")
    target_compile_options(${target} PRIVATE -${opt})
  endif()
endfunction()

# Helpers every firmware test links: the allocation guard and the workspace sampler.
add_library(stewart_test_support STATIC support/alloc_guard.cpp)
# station/link: the host's command signer, header-only, which the benches sign with.
target_include_directories(stewart_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/station)
target_link_libraries(stewart_test_support PUBLIC stewart_firmware)

# The operator-only build tests the operator's side and nothing else.
if(STEWART_STATION_ONLY)
  add_subdirectory(station)
  return()
endif()

add_subdirectory(fixedpoint)
add_subdirectory(model)
add_subdirectory(control)
add_subdirectory(estimation)
add_subdirectory(protocol)
add_subdirectory(fastloop)
add_subdirectory(runtime)
if(STEWART_TARGET STREQUAL "host")
  add_subdirectory(station)
  add_subdirectory(host_sim)
  add_subdirectory(bench)
  if(STEWART_BUILD_NAME STREQUAL "host")
    add_subdirectory(pl)
  endif()
endif()
add_subdirectory(golden)
add_subdirectory(firmware)

# The repository stands alone: nothing refers outside it, every page's link resolves; and
# its pages build into the documentation site with MkDocs' --strict (a broken link, a page
# or an image missing fails).
if(STEWART_BUILD_NAME STREQUAL "host")
  add_test(NAME ${STEWART_TEST_PREFIX}.repository_stands_alone
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repo/stands_alone.py ${PROJECT_SOURCE_DIR})
  add_test(NAME ${STEWART_TEST_PREFIX}.code_is_formatted COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh)
  set_tests_properties(${STEWART_TEST_PREFIX}.code_is_formatted PROPERTIES PASS_REGULAR_EXPRESSION "files follow")
  add_test(NAME ${STEWART_TEST_PREFIX}.docs_site_builds_strict
           COMMAND mkdocs build --strict -q -f ${PROJECT_SOURCE_DIR}/mkdocs.yml -d ${CMAKE_BINARY_DIR}/site)
endif()
