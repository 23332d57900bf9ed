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
