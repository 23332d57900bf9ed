# The operator's side (station/), on its own: the preset `station` builds and runs these on a
# machine without the simulator's packages; the tests that need a twin to talk to run where
# the simulator is built too.

# The operator's side: transports, session, parameters, PlotJuggler, the MCAP reader, the
# shared session, motion from the world (earthquakes, sea states, vehicle cues from a file and
# live), and trajectory files (data/, which the simulator's tests stream as well).
add_executable(station_tests station_test.cpp shared_link_test.cpp trajectory_test.cpp motion_test.cpp live_cues_test.cpp)
target_link_libraries(station_tests PRIVATE stewart_station stewart_shared stewart_motion stewart_record stewart_trajectory stewart_warnings util
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.station COMMAND station_tests)

# The POSIX shells' parameter and key files (bsp/posix), on the host.
add_executable(board_files_tests board_files_test.cpp)
target_link_libraries(board_files_tests PRIVATE stewart_bsp_posix stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.board_files COMMAND board_files_tests)

# The MCAP writer against a reader written from the specification.
add_executable(mcap_tests mcap_writer_test.cpp)
target_link_libraries(mcap_tests PRIVATE stewart_record stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.mcap COMMAND mcap_tests)

# The same writer's file read by @mcap/core (tools/node, installed by toolchain/deps.sh):
# indexed and streamed with CRC validation, every message found.
add_executable(make_mcap_sample make_mcap_sample.cpp)
target_link_libraries(make_mcap_sample PRIVATE stewart_record stewart_warnings)
add_test(NAME ${STEWART_TEST_PREFIX}.mcap_independent_reader
         COMMAND sh -c "$<TARGET_FILE:make_mcap_sample> $1 && node ${PROJECT_SOURCE_DIR}/tools/node/mcap_check.mjs $1"
                 sh ${CMAKE_CURRENT_BINARY_DIR}/sample.mcap)
set_tests_properties(${STEWART_TEST_PREFIX}.mcap_independent_reader PROPERTIES PASS_REGULAR_EXPRESSION
  "\"indexed\":750,\"streamed\":750,\"perTopic\":\\{\"/sample/json\":500,\"/sample/raw\":250\\}")

# The browser HMI's server side: paths, access, requests, geometry, the tabs' queues.
add_executable(hmi_tests hmi_test.cpp control_arbiter_test.cpp)
target_link_libraries(hmi_tests PRIVATE stewart_hmi stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.hmi COMMAND hmi_tests)

# stewartctl as a user types it, with nothing to talk to: its first verbs need no link.
add_test(NAME ${STEWART_TEST_PREFIX}.stewartctl_key_generate
         COMMAND sh -c "rm -rf \"$1\" && XDG_CONFIG_HOME=\"$1\" \"$2\" key generate --json && test \"$(stat -c %a \"$1/stewart/key\")\" = 600 && ! XDG_CONFIG_HOME=\"$1\" \"$2\" key generate"
                 sh ${CMAKE_CURRENT_BINARY_DIR}/key_generate $<TARGET_FILE:stewartctl>)
set_tests_properties(${STEWART_TEST_PREFIX}.stewartctl_key_generate PROPERTIES PASS_REGULAR_EXPRESSION "\"key_file\":")
add_test(NAME ${STEWART_TEST_PREFIX}.stewartctl_controller_list COMMAND stewartctl --json controller)
set_tests_properties(${STEWART_TEST_PREFIX}.stewartctl_controller_list PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"id\":0,\"name\":\"fl-lqr\".*\"id\":1,\"name\":\"kinematic\"")
# check and reach in the user's frames (--set): home's height in a work frame raised 200 mm is
# past the stroke (exit 1, in words); another parameter is a usage error (exit 2).
add_test(NAME ${STEWART_TEST_PREFIX}.stewartctl_check_in_frames
         COMMAND sh -c "\"$1\" --json check 0 0 0.32 0 0 0 --set work_z_m=0.2; a=$?; \"$1\" check 0 0 0.32 0 0 0 --set lqr_q_x=1 2>&1; b=$?; test $a -eq 1 -a $b -eq 2 && echo exits-1-and-2"
                 sh $<TARGET_FILE:stewartctl>)
set_tests_properties(${STEWART_TEST_PREFIX}.stewartctl_check_in_frames PROPERTIES PASS_REGULAR_EXPRESSION
                     "\"limit\":\"leg_long\".*27\\.2 mm past its soft maximum.*not 'lqr_q_x'.*exits-1-and-2")

# The build itself: the operator's side configured without the simulator's packages.
if(STEWART_STATION_ONLY)
  add_test(NAME ${STEWART_TEST_PREFIX}.built_without_the_simulator
           COMMAND sh -c "! grep -E '^(ODE_FOUND|verilator_DIR|ODE_LIBRARIES):' \"$1\" && test ! -e \"$2/stewart_sim\""
                   sh ${CMAKE_BINARY_DIR}/CMakeCache.txt ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
endif()

# Against the real-time twin, which the simulator builds.
if(TARGET stewart_sim)
  # stewartctl and the twin as two processes, end to end (about 45 s of real time).
  add_test(NAME ${STEWART_TEST_PREFIX}.stewartctl_e2e
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/stewartctl_e2e.py $<TARGET_FILE_DIR:stewartctl>
                   ${PROJECT_SOURCE_DIR}/tools/node/mcap_check.mjs)
  set_tests_properties(${STEWART_TEST_PREFIX}.stewartctl_e2e PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "all passed")

  # The C++ offboard controller on the twin (about 8 s of real time).
  add_test(NAME ${STEWART_TEST_PREFIX}.offboard_pd_e2e
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/offboard_pd_e2e.py $<TARGET_FILE:offboard_pd>
                   $<TARGET_FILE:stewart_sim>)
  set_tests_properties(${STEWART_TEST_PREFIX}.offboard_pd_e2e PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "all passed")

  # The page in Debian's Chromium against `stewartctl serve --twin` (about 90 s of real
  # time), screenshots in build/<preset>/hmi. Not under the sanitizers: the page and the
  # browser are what is tested, and the sanitized build runs the same server through hmi_tests.
  if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
    add_test(NAME ${STEWART_TEST_PREFIX}.hmi_browser
             COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/hmi_browser.mjs $<TARGET_FILE:stewartctl> ${CMAKE_BINARY_DIR}/hmi)
    set_tests_properties(${STEWART_TEST_PREFIX}.hmi_browser PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE
                         PASS_REGULAR_EXPRESSION "hmi browser: [1-9][0-9]* passed, 0 failed")
  endif()
endif()
