# libFuzzer targets (clang, preset `fuzz`): `make test` runs each for a fixed number of
# inputs from a fixed seed; `make fuzz` runs them for longer with a corpus in build/fuzz.
set(STEWART_FUZZ_RUNS 200000 CACHE STRING "inputs per fuzz target in make test")
foreach(target hfi_a9 witmotion link link_messages pil signed slot_store)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE stewart_firmware)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${STEWART_BUILD_NAME}.${target}
           COMMAND fuzz_${target} -runs=${STEWART_FUZZ_RUNS} -seed=1 -max_len=4096)
endforeach()

# The host tools' network decoders: what a Foxglove client sends stewartctl, and what a
# platform sends a LinkSession (station/; nlohmann-json is header-only).
set(STEWART_STATION_DIR ${PROJECT_SOURCE_DIR}/station)
add_executable(fuzz_foxglove_ops fuzz_foxglove_ops.cpp ${STEWART_STATION_DIR}/live/foxglove_protocol.cpp)
add_executable(fuzz_link_session fuzz_link_session.cpp ${STEWART_STATION_DIR}/link/link_session.cpp)
# And what a browser tab sends stewartctl serve.
add_executable(fuzz_hmi_request fuzz_hmi_request.cpp ${STEWART_STATION_DIR}/hmi/hmi_requests.cpp
                                ${STEWART_STATION_DIR}/workspace/workspace_view.cpp)
foreach(target foxglove_ops link_session hmi_request)
  target_include_directories(fuzz_${target} PRIVATE ${STEWART_STATION_DIR})
  target_link_libraries(fuzz_${target} PRIVATE stewart_firmware)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${STEWART_BUILD_NAME}.${target}
           COMMAND fuzz_${target} -runs=${STEWART_FUZZ_RUNS} -seed=1 -max_len=4096)
endforeach()
