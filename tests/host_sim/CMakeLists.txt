# Trajectory files an operator streams (tests/station/data), which the simulator reads too.
set(STEWART_TRAJECTORY_DATA ${PROJECT_SOURCE_DIR}/tests/station/data)

add_executable(host_sim_tests streamed_scenarios_test.cpp)
target_link_libraries(host_sim_tests PRIVATE stewart_scenarios stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.host_sim COMMAND host_sim_tests)

add_executable(plant_tests plant_test.cpp)
target_link_libraries(plant_tests PRIVATE stewart_plant stewart_test_support stewart_warnings
                      ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.plant COMMAND plant_tests)

# SIL links the simulator's own allocation counter, so not the test allocation guard.
add_executable(sil_tests sil_test.cpp)
target_link_libraries(sil_tests PRIVATE stewart_sil stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.sil COMMAND sil_tests)
# The stepped simulation (sil/sil_session.hpp), what the Python package's environment steps.
add_executable(sil_session_tests sil_session_test.cpp)
target_link_libraries(sil_session_tests PRIVATE stewart_sil stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.sil_session COMMAND sil_session_tests)

# The myRIO shell's FPGA I/O against the stand-in for NI's library, built for the host.
add_library(fake_nifpga_host SHARED ${PROJECT_SOURCE_DIR}/tests/myrio/fake_nifpga.c)
set_target_properties(fake_nifpga_host PROPERTIES OUTPUT_NAME NiFpga LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fake_nifpga)
target_link_libraries(fake_nifpga_host PRIVATE Threads::Threads)
add_executable(myrio_io_tests myrio_io_test.cpp ${PROJECT_SOURCE_DIR}/bsp/myrio/myrio_io.cpp ${PROJECT_SOURCE_DIR}/bsp/myrio/nifpga.cpp)
target_include_directories(myrio_io_tests PRIVATE ${PROJECT_SOURCE_DIR}/bsp/myrio)
target_compile_definitions(myrio_io_tests PRIVATE STEWART_FAKE_NIFPGA="$<TARGET_FILE:fake_nifpga_host>")
target_link_libraries(myrio_io_tests PRIVATE stewart_firmware stewart_warnings ${CMAKE_DL_LIBS} ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_dependencies(myrio_io_tests fake_nifpga_host)
add_test(NAME ${STEWART_TEST_PREFIX}.myrio_io COMMAND myrio_io_tests)

# The real-time twin over UDP on loopback (real time, about 9 s).
add_executable(twin_tests twin_test.cpp)
target_link_libraries(twin_tests PRIVATE stewart_sil stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})
add_test(NAME ${STEWART_TEST_PREFIX}.twin COMMAND twin_tests)
set_tests_properties(${STEWART_TEST_PREFIX}.twin PROPERTIES TIMEOUT 120)

# The Zynq images in QEMU: built here, run by the zynq-pil build's ctest, which knows them.
add_executable(pil_tests pil_test.cpp zynq_image_test.cpp zynq_store_test.cpp)
target_link_libraries(pil_tests PRIVATE stewart_sil stewart_warnings ${STEWART_GTEST_MAIN} ${STEWART_GTEST_LIBS})

# stewart_model as a user calls it: JSON out, errors on stderr with a non-zero exit.
set(_m $<TARGET_FILE:stewart_model>)
set(_n ${STEWART_TEST_PREFIX}.stewart_model)
add_test(NAME ${_n}.ik_home COMMAND ${_m} ik 0 0 0.32 0 0 0)
set_tests_properties(${_n}.ik_home PROPERTIES PASS_REGULAR_EXPRESSION
  "^\\{\"legs_m\":\\[0\\.3284199632[0-9]*,.*\"jacobian\":\\[\\[")
add_test(NAME ${_n}.fk_round_trip COMMAND ${_m} --profile paper fk 0.378706999 0.403152758
         0.405962759 0.401634640 0.369223872 0.383458625)
set_tests_properties(${_n}.fk_round_trip PROPERTIES PASS_REGULAR_EXPRESSION
  "\"pose\":\\[0\\.0(19999|20000)[0-9]*,-0\\.0(29999|30000)[0-9]*,0\\.3(79999|80000)[0-9]*,.*\"converged\":true")
add_test(NAME ${_n}.fk_impossible COMMAND ${_m} fk 0.6 0.2 0.33 0.33 0.33 0.33)
set_tests_properties(${_n}.fk_impossible PROPERTIES WILL_FAIL TRUE)
add_test(NAME ${_n}.lqr_paper_is_continuous COMMAND ${_m} --profile paper lqr)
set_tests_properties(${_n}.lqr_paper_is_continuous PROPERTIES PASS_REGULAR_EXPRESSION
  "^\\{\"K\":\\[\\[1\\.73205080756887[0-9]*,.*\"design\":\"continuous\"")
# A program's own options after the verb, as a user types them (issue 31).
add_test(NAME ${_n}.lqr_profile_after_the_verb COMMAND ${_m} lqr --profile paper)
set_tests_properties(${_n}.lqr_profile_after_the_verb PROPERTIES PASS_REGULAR_EXPRESSION "\"design\":\"continuous\"")
add_test(NAME ${_n}.lqr_default_is_discrete COMMAND ${_m} lqr)
set_tests_properties(${_n}.lqr_default_is_discrete PROPERTIES PASS_REGULAR_EXPRESSION "\"design\":\"discrete\"")
add_test(NAME ${_n}.dynamics COMMAND ${_m} dynamics 0 0 0.32 0 0 0 0 0 0 0 0 0)
set_tests_properties(${_n}.dynamics PROPERTIES PASS_REGULAR_EXPRESSION
  "^\\{\"M\":\\[\\[.*\"C_nu\":\\[0\\.0,0\\.0,0\\.0,0\\.0,0\\.0,0\\.0\\],\"G\":\\[[-0-9.e]+,[-0-9.e]+,6\\.89[0-9]*,.*\"H\":\\[\\[")
add_test(NAME ${_n}.trajectory COMMAND ${_m} trajectory ${STEWART_TRAJECTORY_DATA}/circle.csv)
set_tests_properties(${_n}.trajectory PROPERTIES PASS_REGULAR_EXPRESSION "\"rows\":9,\"start_s\":0\\.0,\"end_s\":8\\.0")
add_test(NAME ${_n}.trajectory_broken COMMAND ${_m} trajectory ${STEWART_TRAJECTORY_DATA}/broken.csv)
set_tests_properties(${_n}.trajectory_broken PROPERTIES WILL_FAIL TRUE)
add_test(NAME ${_n}.trajectory_broken_says_line COMMAND sh -c "${_m} trajectory ${STEWART_TRAJECTORY_DATA}/broken.csv 2>&1; true")
set_tests_properties(${_n}.trajectory_broken_says_line PROPERTIES PASS_REGULAR_EXPRESSION "broken.csv:3: expected 7 fields")
# The closed loop's linear model's numbers: every controller's law, and the parameters as set.
add_test(NAME ${_n}.loop COMMAND ${_m} loop)
set_tests_properties(${_n}.loop PROPERTIES PASS_REGULAR_EXPRESSION
  "\"controllers\":\\{\"fl-lqr\":\\{\"kind\":\"commanded\",\"feedforward\":true,\"kp\":\\[1\\.71467968[0-9]*,.*\"kd\":\\[2\\.01293318[0-9]*,.*\"kinematic\":\\{\"kind\":\"ahead\".*\"pid\":\\{\"kind\":\"commanded\".*\"smc\":\\{\"kind\":\"commanded\"")
add_test(NAME ${_n}.loop_with_sets COMMAND ${_m} loop --set kp_duty_per_m=100 --set lqr_q_x=3000)
set_tests_properties(${_n}.loop_with_sets PROPERTIES PASS_REGULAR_EXPRESSION
  "\"params\":\\{\"kp_duty_per_m\":100\\.0,\"lqr_q_x\":3000\\.0\\}.*\"kp\":100\\.0,")
add_test(NAME ${_n}.loop_refusal_in_the_firmwares_words COMMAND sh -c "${_m} loop --set lqr_q_x=1e9 2>&1; true")
set_tests_properties(${_n}.loop_refusal_in_the_firmwares_words PROPERTIES PASS_REGULAR_EXPRESSION
  "lqr_q_x=1e9: refused, out_of_range \\(the value is outside the parameter's range\\)")
# Motion from the world: earthquakes and sea states on the SIL and the twin (stewartctl motion).
add_test(NAME ${STEWART_TEST_PREFIX}.frames_pivot
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/pivot_demo_test.py $<TARGET_FILE:stewart_sim>
                 ${CMAKE_CURRENT_BINARY_DIR}/frames_pivot)
add_test(NAME ${STEWART_TEST_PREFIX}.motion_sources
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/motion_sources_test.py $<TARGET_FILE:stewartctl>
                 $<TARGET_FILE:stewart_sim> ${CMAKE_CURRENT_BINARY_DIR}/motion_sources)
# Vehicle cues live over UDP through the washout filter, on the twin (stewartctl motion live).
add_test(NAME ${STEWART_TEST_PREFIX}.motion_live
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/motion_live_test.py $<TARGET_FILE:stewartctl>
                 ${CMAKE_CURRENT_BINARY_DIR}/motion_live)
set_tests_properties(${STEWART_TEST_PREFIX}.motion_live PROPERTIES TIMEOUT 180 PASS_REGULAR_EXPRESSION "all passed")
# The workspace queries: the firmware's own check, in words; the reach along an axis; a slice.
add_test(NAME ${_n}.check_home COMMAND ${_m} check 0 0 0.32 0 0 0)
set_tests_properties(${_n}.check_home PROPERTIES PASS_REGULAR_EXPRESSION "^\\{\"ok\":true,.*\"text\":\"inside the workspace\"")
add_test(NAME ${_n}.check_names_the_joint COMMAND sh -c "${_m} check 0 0 0.32 0 0 1.55; test $? -eq 1")
set_tests_properties(${_n}.check_names_the_joint PROPERTIES PASS_REGULAR_EXPRESSION
  "\"reason\":\"joint_out_of_range\",\"limit\":\"platform_joint\",\"leg\":[1-6],.*\"text\":\"the platform joint of leg [1-6] tilts 45\\.8 deg, past its 45\\.0 deg\"")
add_test(NAME ${_n}.check_goto_path COMMAND sh -c "${_m} check 0 0 0.28 0 0 1.2 --from 0 0 0.28 0 0 -1.2 --time 100; test $? -eq 1")
set_tests_properties(${_n}.check_goto_path PROPERTIES PASS_REGULAR_EXPRESSION "\"limit\":\"leg_short\",.*\"at\":0\\.125,")
add_test(NAME ${_n}.reach_yaw COMMAND ${_m} reach 0 0 0.32 0 0 0 --along -yaw)
set_tests_properties(${_n}.reach_yaw PROPERTIES PASS_REGULAR_EXPRESSION
  "\"distance\":1\\.50[0-9]*,\"distance_deg\":86\\.[0-9]*,\"limited\":true,.*\"limit\":\"platform_joint\"")
add_test(NAME ${_n}.slice COMMAND ${_m} slice --n 5 --half 0.1 0.1)
set_tests_properties(${_n}.slice PROPERTIES PASS_REGULAR_EXPRESSION "\"axes\":\\[\"x\",\"y\"\\],.*\"n\":5,.*\"inside_fraction\":1\\.0")
add_test(NAME ${_n}.workspace_slice
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/workspace_slice_test.py ${_m} ${CMAKE_CURRENT_BINARY_DIR}/workspace_slice)
foreach(bad "ik 1 2" "ik 0 0 0.32 0 0 nan" "fk 1 2 3 4 5 6 --guess 1" "lqr --design x" "--profile moon ik 0 0 0.3 0 0 0" "explode"
            "loop --set nope=1" "loop --set lqr_q_x" "loop --set lqr_q_x=0" "loop --set lqr_q_x=nan" "loop --set duty_limit=0.5"
            "check 0 0 0.32" "check 0 0 0.32 0 0 nan" "check 0 0 0.32 0 0 0 --from 0 0 0.32 0 0 0" "check 0 0 0.32 0 0 0 --time 1"
            "reach 0 0 0.32 0 0 0" "reach 0 0 0.32 0 0 0 --along up" "reach 0 0 0.32 0 0 0 --along x --max 0"
            "reach 0 0 0.32 0 0 0 --along x --step -1" "slice --axes x" "slice --axes x,x" "slice --n 1000" "slice --half 0 0.1"
            "slice --centre 0 0 inf 0 0 0")
  string(REPLACE " " ";" _args "${bad}")
  string(MAKE_C_IDENTIFIER "${bad}" _id)
  add_test(NAME ${_n}.rejects_${_id} COMMAND ${_m} ${_args})
  set_tests_properties(${_n}.rejects_${_id} PROPERTIES WILL_FAIL TRUE)
endforeach()

# imu-decode on captures made by a committed generator (no binary files in the repository).
add_executable(make_imu_capture make_imu_capture.cpp)
target_link_libraries(make_imu_capture PRIVATE stewart_firmware stewart_warnings)
foreach(fmt hfi-a9 witmotion)
  add_test(NAME ${_n}.imu_decode_${fmt}_capture
           COMMAND make_imu_capture ${fmt} ${CMAKE_CURRENT_BINARY_DIR}/${fmt}.bin)
  set_tests_properties(${_n}.imu_decode_${fmt}_capture PROPERTIES FIXTURES_SETUP capture_${fmt})
endforeach()
add_test(NAME ${_n}.imu_decode_hfi COMMAND ${_m} imu-decode ${CMAKE_CURRENT_BINARY_DIR}/hfi-a9.bin)
set_tests_properties(${_n}.imu_decode_hfi PROPERTIES FIXTURES_REQUIRED capture_hfi-a9 PASS_REGULAR_EXPRESSION
  "\\{\"type\":\"gyro_accel_mag\",\"stamp\":1000,\"gyro_rad_s\":\\[0\\.5,-0\\.25,0\\.125\\],\"accel_g\":\\[0\\.0,0\\.0,1\\.0\\],\"mag\":\\[0\\.2[0-9]*,0\\.3[0-9]*,0\\.4[0-9]*\\]\\}\n\\{\"type\":\"euler\",\"stamp\":2000,\"euler_deg\":\\[1\\.5,-2\\.5,90\\.0\\]\\}.*\\{\"frames\":5,\"crc_errors\":[1-9][0-9]*,\"bytes_skipped\":52\\}")
add_test(NAME ${_n}.imu_decode_witmotion COMMAND ${_m} imu-decode ${CMAKE_CURRENT_BINARY_DIR}/witmotion.bin --format witmotion)
set_tests_properties(${_n}.imu_decode_witmotion PROPERTIES FIXTURES_REQUIRED capture_witmotion PASS_REGULAR_EXPRESSION
  "\\{\"type\":\"accel\",\"g\":\\[0\\.0,0\\.0,1\\.0\\],\"temp_c\":25\\.1[0-9]*\\}\n\\{\"type\":\"gyro\",\"deg_s\":\\[1000\\.0,0\\.0,0\\.0\\],\"temp_c\":25\\.0\\}\n\\{\"type\":\"angle\",\"deg\":\\[45\\.0,0\\.0,-90\\.0\\]\\}\n\\{\"frames\":3,\"crc_errors\":[1-9][0-9]*,\"bytes_skipped\":14")
add_test(NAME ${_n}.imu_decode_missing_file COMMAND ${_m} imu-decode /nonexistent.bin)
set_tests_properties(${_n}.imu_decode_missing_file PROPERTIES WILL_FAIL TRUE)

# link-decode on a capture of a real firmware session (bench plant, both directions).
add_executable(make_link_capture make_link_capture.cpp)
target_link_libraries(make_link_capture PRIVATE stewart_test_support stewart_firmware stewart_warnings)
add_test(NAME ${_n}.link_decode_capture COMMAND make_link_capture ${CMAKE_CURRENT_BINARY_DIR}/link.bin)
set_tests_properties(${_n}.link_decode_capture PROPERTIES FIXTURES_SETUP capture_link)
add_test(NAME ${_n}.link_decode COMMAND ${_m} link-decode ${CMAKE_CURRENT_BINARY_DIR}/link.bin)
set_tests_properties(${_n}.link_decode PROPERTIES FIXTURES_REQUIRED capture_link PASS_REGULAR_EXPRESSION
  "\\{\"type\":\"telemetry\",\"seq\":0,\"time_ms\":10,\"mode\":\"init\".*\"type\":\"arm\",\"seq\":1,\"signed\":\\{\"key_id\":3,\"sender\":0,\"stamp\":[0-9]+\\}\\}\n\\{\"type\":\"ack\",\"seq\":[0-9]+,\"command\":\"arm\",\"command_seq\":1\\}.*\"type\":\"goto_pose\",\"seq\":2,\"signed\":\\{[^}]*\\},\"pose\":\\[0\\.00499.*\"duration_ms\":1000\\}.*\"type\":\"nack\",\"seq\":[0-9]+,\"command\":\"goto_pose\",\"command_seq\":3,\"reason\":\"too_fast\",\"meaning\":\"[^\"]*\"\\}.*\"mode\":\"run\".*\\{\"type\":\"undecodable\",\"reason\":\"bad_version\",\"first_byte\":1,\"bytes\":4\\}.*\\{\"frames\":[0-9]+,\"crc_errors\":1,\"malformed\":1,\"oversized\":0,\"undecodable\":1\\}")
add_test(NAME ${_n}.link_decode_missing_file COMMAND ${_m} link-decode /nonexistent.bin)
set_tests_properties(${_n}.link_decode_missing_file PROPERTIES WILL_FAIL TRUE)

# Generated documentation must match the committed page (`make docs` rewrites it).
add_test(NAME ${STEWART_TEST_PREFIX}.docs_faults_current
         COMMAND sh -c "$<TARGET_FILE:stewart_docs> faults > faults.md && ${CMAKE_COMMAND} -E compare_files faults.md ${PROJECT_SOURCE_DIR}/docs/faults.md || { echo 'docs/faults.md is stale: run make docs'; exit 1; }")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_parameters_current
         COMMAND sh -c "$<TARGET_FILE:stewart_docs> parameters > parameters.md && ${CMAKE_COMMAND} -E compare_files parameters.md ${PROJECT_SOURCE_DIR}/docs/parameters.md || { echo 'docs/parameters.md is stale: run make docs'; exit 1; }")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_protocol_current
         COMMAND sh -c "$<TARGET_FILE:stewart_docs> protocol ${PROJECT_SOURCE_DIR}/docs/protocol.md > protocol.md && ${CMAKE_COMMAND} -E compare_files protocol.md ${PROJECT_SOURCE_DIR}/docs/protocol.md || { echo 'docs/protocol.md is stale: run make docs'; exit 1; }")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_controllers_current
         COMMAND sh -c "$<TARGET_FILE:stewart_docs> controllers ${PROJECT_SOURCE_DIR}/docs/controllers.md > controllers.md && ${CMAKE_COMMAND} -E compare_files controllers.md ${PROJECT_SOURCE_DIR}/docs/controllers.md || { echo 'docs/controllers.md is stale: run make docs'; exit 1; }")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_estimators_current
         COMMAND sh -c "$<TARGET_FILE:stewart_docs> estimators ${PROJECT_SOURCE_DIR}/docs/estimators.md > estimators.md && ${CMAKE_COMMAND} -E compare_files estimators.md ${PROJECT_SOURCE_DIR}/docs/estimators.md || { echo 'docs/estimators.md is stale: run make docs'; exit 1; }")
# A page without the markers is refused, in words, and nothing is printed of it.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/no_markers.md "# a page\n")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_protocol_needs_its_markers
         COMMAND $<TARGET_FILE:stewart_docs> protocol ${CMAKE_CURRENT_BINARY_DIR}/no_markers.md)
set_tests_properties(${STEWART_TEST_PREFIX}.docs_protocol_needs_its_markers PROPERTIES
                     PASS_REGULAR_EXPRESSION "must hold the lines")
add_test(NAME ${STEWART_TEST_PREFIX}.docs_controllers_needs_its_markers
         COMMAND $<TARGET_FILE:stewart_docs> controllers ${CMAKE_CURRENT_BINARY_DIR}/no_markers.md)
set_tests_properties(${STEWART_TEST_PREFIX}.docs_controllers_needs_its_markers PROPERTIES
                     PASS_REGULAR_EXPRESSION "must hold the lines")

# stewart_sim as a user calls it: the summary JSON last, plots from its output, clear errors.
set(_s $<TARGET_FILE:stewart_sim>)
set(_n2 ${STEWART_TEST_PREFIX}.stewart_sim)
add_test(NAME ${_n2}.short_step_and_plots
         COMMAND sh -c "rm -rf sim_out && ${_s} --scenario step --duration 3 --seed 7 --out sim_out --quiet | tail -n 1 | grep -q '\"ok\":true' && cmp -s sim_out/summary.json sim_out/summary.json && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/plot_run.py sim_out && /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/sim_table.py sim_out/summary.json && ls sim_out/positions.png sim_out/orientations.png sim_out/velocities.png sim_out/forces.png sim_out/errors.png")
foreach(_bad "--scenario nope" "--duration -1" "--controller nope" "--profile fast" "--faults melt@1"
             "--payload-offset 0,0,0.1" "--payload-mass 1 --payload-offset 1,2" "--seed" "--frobnicate 1"
             "--key k" "--insecure" "--realtime --scenario step" "--realtime --out x"
             "--realtime --link tcp:127.0.0.1:5005" "--realtime --link udp:127.0.0.1" "--realtime --key-id 300"
             "--realtime --duration 1 --key /nonexistent/key" "--pot-error 200,0.01" "--pot-error 10"
             "--pot-error 10,0.5" "--pot-error -1,0" "--fastloop fpga" "--fastloop rtl --pil x.elf"
             "--realtime --fastloop rtl" "--scenario random --trajectory x.csv" "--trajectory-out x.csv"
             "--scenario random --duration 1 --trajectory-out /nonexistent/dir/x.csv" "--realtime --scenario random"
             "--set lqr_q_x" "--set nope=1" "--set lqr_q_x=0" "--set lqr_q_x=1e9" "--set lqr_q_x=nan"
             "--set duty_limit=0.5" "--realtime --set lqr_q_x=50")
  string(MAKE_C_IDENTIFIER "${_bad}" _id)
  separate_arguments(_args UNIX_COMMAND "${_bad}")
  add_test(NAME ${_n2}.rejects${_id} COMMAND ${_s} ${_args} --quiet)
  set_tests_properties(${_n2}.rejects${_id} PROPERTIES WILL_FAIL TRUE)
endforeach()
# The random scenario as a user calls it: run, and its trajectory written as a file that
# stewartctl stream (and --trajectory) take.
add_test(NAME ${_n2}.random_scenario_and_its_file
         COMMAND sh -c "rm -f random.csv && ${_s} --scenario random --duration 3 --seed 4 --trajectory-out random.csv --quiet | tail -n 1 | grep -q '\"scenario\":\"random\".*\"ok\":true' && head -n 1 random.csv | grep -qx 't,x,y,z,roll,pitch,yaw' && ${_s} --trajectory random.csv --quiet | tail -n 1 | grep -q '\"ok\":true'")
# A parameter set in IDLE before the run (FL-LQR's weight: its gain redesigned before the
# arm), named in the summary.
add_test(NAME ${_n2}.set_a_parameter_before_the_run
         COMMAND sh -c "${_s} --scenario step --duration 3 --set lqr_q_x=120 --set lqr_r_yaw=2.5 --quiet | tail -n 1 | grep -q '\"params\":{\"lqr_q_x\":120.0,\"lqr_r_yaw\":2.5}.*\"ok\":true'")
# The twin for a second, idle, on any free port (the host and sanitizer builds run this at
# once): its lateness report as JSON.
add_test(NAME ${_n2}.realtime_reports_lateness COMMAND ${_s} --realtime --link udp:127.0.0.1:0 --duration 1)
set_tests_properties(${_n2}.realtime_reports_lateness PROPERTIES PASS_REGULAR_EXPRESSION
  "\\{\"target\":\"twin\",\"ok\":true,\"link\":\"127\\.0\\.0\\.1:[1-9][0-9]*\",\"ticks\":1000,\"slips\":[0-9]+,\"late_us\":\\{\"p50\":")
add_test(NAME ${_n2}.payload_and_faults
         COMMAND ${_s} --scenario hold --duration 2 --payload-mass 0.3 --payload-offset 0.02,0,0.01 --faults link_garbage@0.5+1 --quiet)

# The closed loop with the fabric fast loop's RTL in it: the step scenario's figures equal
# the C++ run's, bit for bit (issue 17; about 6 s).
add_test(NAME ${_n2}.fastloop_rtl_same_bits
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fastloop_rtl_same_bits.py ${_s} step)

# Campaigns (tools/campaign): a small one planned, run whole, run as four shards under GNU
# parallel and with a shard killed and resumed, all equal run for run; its report; what
# must fail (about 20 s). Then the same campaign as a Slurm job array on a one-node cluster
# that the test starts itself (slurmctld, slurmd and munged on localhost), skipped with its
# reason where such a cluster cannot start. Not under the sanitizers: the runs are the same
# stewart_sim paths the sanitizer build already runs.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME ${STEWART_TEST_PREFIX}.campaign_e2e
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_e2e.py ${_s} ${CMAKE_CURRENT_BINARY_DIR}/campaign_e2e)
  set_tests_properties(${STEWART_TEST_PREFIX}.campaign_e2e PROPERTIES PROCESSORS 2)
  add_test(NAME ${STEWART_TEST_PREFIX}.campaign_slurm
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm.py ${_s} ${CMAKE_CURRENT_BINARY_DIR}/campaign_slurm)
  set_tests_properties(${STEWART_TEST_PREFIX}.campaign_slurm PROPERTIES PROCESSORS 2 SKIP_RETURN_CODE 77 TIMEOUT 600)
  # The estimation budget of the smoke campaign's twice-noisy slice (3 runs x 3 variants).
  add_test(NAME ${STEWART_TEST_PREFIX}.estimation_budget_e2e
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/estimation_budget_e2e.py ${_s} ${CMAKE_CURRENT_BINARY_DIR}/estimation_budget_e2e)
  set_tests_properties(${STEWART_TEST_PREFIX}.estimation_budget_e2e PROPERTIES PROCESSORS 2)
endif()
# Every controller on the same platforms: the comparison's plan, its refusals, and a small
# one run whole into its side-by-side report (8 runs of 3 s, about 15 s).
add_test(NAME ${STEWART_TEST_PREFIX}.campaign_compare
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_compare.py $<TARGET_FILE:stewart_sim>
                 ${CMAKE_CURRENT_BINARY_DIR}/campaign_compare)
set_tests_properties(${STEWART_TEST_PREFIX}.campaign_compare PROPERTIES PROCESSORS 2)
# docs/controllers.md's guide, followed on a copy of the repository: a new controller from
# the template, its unit tests, the SIL, the docs (a host build of three targets in the copy;
# ccache finds what the guide leaves unchanged).
add_test(NAME ${STEWART_TEST_PREFIX}.controller_guide
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/controller_guide.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/controller_guide)
set_tests_properties(${STEWART_TEST_PREFIX}.controller_guide PROPERTIES PROCESSORS 2 TIMEOUT 900)
# tools/frf.py on a known lag, on bad inputs, on the multisine run and its recording, and
# beside the linearised loop's model (with and without backlash).
add_test(NAME ${STEWART_TEST_PREFIX}.frf
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frf_test.py $<TARGET_FILE:stewart_sim>
                 $<TARGET_FILE:stewartctl> $<TARGET_FILE:stewart_model> ${CMAKE_CURRENT_BINARY_DIR}/frf)
# The campaign tool reads the controllers' and estimators' names from the firmware's tables, as compiled.
add_test(NAME ${STEWART_TEST_PREFIX}.campaign_controllers_are_the_tables
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign_controllers.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:stewart_docs>)

# Ten simulated minutes of random scenarios with random faults over two workers.
add_test(NAME ${STEWART_TEST_PREFIX}.soak_10_minutes
         COMMAND $<TARGET_FILE:stewart_soak> --hours 0.1667 --jobs 2 --seed 1 --faults random)
set_tests_properties(${STEWART_TEST_PREFIX}.soak_10_minutes PROPERTIES PROCESSORS 2)
add_test(NAME ${_n2}.streams_a_trajectory
         COMMAND ${_s} --trajectory ${STEWART_TRAJECTORY_DATA}/circle.csv --quiet)
set_tests_properties(${_n2}.streams_a_trajectory PROPERTIES PASS_REGULAR_EXPRESSION "\"ok\":true.*\"faults\":\\[\\]")
add_test(NAME ${_n2}.broken_trajectory_says_line
         COMMAND sh -c "${_s} --trajectory ${STEWART_TRAJECTORY_DATA}/broken.csv --quiet 2>&1; test $? -eq 1")
set_tests_properties(${_n2}.broken_trajectory_says_line PROPERTIES PASS_REGULAR_EXPRESSION "broken\\.csv:3: ")


# The Python package (python/stewart) against the real-time twin: pytest on python/tests,
# with the build's package on PYTHONPATH as the README has it (and stewartctl serve sharing
# the twin with four clients: test_shared.py).
if(TARGET _stewart)
  add_test(NAME ${STEWART_TEST_PREFIX}.python_client
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python STEWART_SIM=$<TARGET_FILE:stewart_sim>
                   STEWART_CTL=$<TARGET_FILE:stewartctl>
                   /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
                   --ignore=${PROJECT_SOURCE_DIR}/python/tests/test_gym.py)
  set_tests_properties(${STEWART_TEST_PREFIX}.python_client PROPERTIES TIMEOUT 300)
  # The Gymnasium environment (stewart.gym), in a test of its own so that ctest runs it beside.
  add_test(NAME ${STEWART_TEST_PREFIX}.python_gym
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python
                   /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/test_gym.py)
  set_tests_properties(${STEWART_TEST_PREFIX}.python_gym PROPERTIES TIMEOUT 300)
endif()
# The package pip installs (python/packaging): into a venv, offline, used from elsewhere.
if(TARGET _sim)
  add_test(NAME ${STEWART_TEST_PREFIX}.python_pip_install
           COMMAND sh ${PROJECT_SOURCE_DIR}/python/tests/pip_install.sh ${CMAKE_BINARY_DIR}/python
                   ${CMAKE_CURRENT_BINARY_DIR}/pip_venv)
  set_tests_properties(${STEWART_TEST_PREFIX}.python_pip_install PROPERTIES TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "and working")
endif()
# The stepped simulation's speed, 100 Hz steps a second on one core (a benchmark, not a test).
add_executable(bench_sil_session bench_sil_session.cpp)
target_link_libraries(bench_sil_session PRIVATE stewart_sil stewart_warnings)
