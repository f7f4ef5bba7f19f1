# libFuzzer targets for the file readers that meet untrusted bytes: .npy, .npz, pickles,
# pose-range tables (TOML), dataset manifests (JSON, with their plans and embedded tables),
# imported meshes (OBJ/PLY/OFF), EXR render passes, PyTorch checkpoints (torch) and HDF5 files
# as dataset shards, dataset.h5 indexes and network weights (hdf5).
#
# Two builds use these sources:
#  * SMPLSYNTH_FUZZ=ON (the `fuzz` preset, clang++-14): the libFuzzer targets, for tools/fuzz.sh.
#  * Any build with the tests (the ASan one in CI): FORMAT_fuzz_replay, the same target with the
#    plain main of replay_main.cpp, and a ctest FORMAT_fuzz_replay that runs it once over every
#    committed seed — what `FORMAT_fuzz -runs=0` does, without a second build of the library.
set(SMPLSYNTH_FUZZ_FORMATS npy npz pickle ranges manifest mesh exr torch hdf5)
# The seeds of each format: its corpus folder, and for range tables the shipped ones where they
# live (a copy in the corpus would drift from ranges/; tools/fuzz.sh reads the same folders).
foreach(format IN LISTS SMPLSYNTH_FUZZ_FORMATS)
  set(SMPLSYNTH_FUZZ_SEEDS_${format} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${format})
endforeach()
list(APPEND SMPLSYNTH_FUZZ_SEEDS_ranges ${PROJECT_SOURCE_DIR}/ranges)

if(NOT SMPLSYNTH_FUZZ)
  foreach(format IN LISTS SMPLSYNTH_FUZZ_FORMATS)
    add_executable(${format}_fuzz_replay ${format}_fuzz.cpp replay_main.cpp)
    target_link_libraries(${format}_fuzz_replay PRIVATE smplsynth)
    add_test(NAME ${format}_fuzz_replay
             COMMAND ${format}_fuzz_replay --timeout 25 ${SMPLSYNTH_FUZZ_SEEDS_${format}})
    # libFuzzer's -rss_limit_mb=2048 (and its -malloc_limit_mb, which defaults to it), in the
    # sanitizer's terms; a release build ignores ASAN_OPTIONS.
    # Leaks inside libraries we cannot fix are suppressed by name (lsan.supp says which and why).
    set_tests_properties(${format}_fuzz_replay PROPERTIES TIMEOUT 300 LABELS fuzz ENVIRONMENT
      "ASAN_OPTIONS=detect_leaks=1:hard_rss_limit_mb=2048:max_allocation_size_mb=2048:allocator_may_return_null=0;LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endforeach()
  return()
endif()
#
# The whole smplsynth library is compiled with coverage instrumentation and ASan/UBSan here, so
# that a fuzzer sees (and checks) the library's own code, not just its entry points. Every UBSan
# finding aborts (-fno-sanitize-recover), so libFuzzer reports it as a crash with a reproducer.

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SMPLSYNTH_FUZZ needs clang's libFuzzer: configure with `cmake --preset fuzz` "
                      "(CMAKE_CXX_COMPILER=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
endif()

set(SMPLSYNTH_FUZZ_SANITIZERS "address,undefined")
set(SMPLSYNTH_FUZZ_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=all -g)

# Instrument the library; anything that links it (the fuzzers, and the CLI, which the default
# build target also builds) gets the sanitizer runtimes, which also define the coverage hooks.
foreach(module IN LISTS SMPLSYNTH_MODULES)
  target_compile_options(smplsynth_${module} PRIVATE
    -fsanitize=fuzzer-no-link,${SMPLSYNTH_FUZZ_SANITIZERS} ${SMPLSYNTH_FUZZ_FLAGS})
endforeach()
target_link_options(smplsynth INTERFACE -fsanitize=${SMPLSYNTH_FUZZ_SANITIZERS})

foreach(format IN LISTS SMPLSYNTH_FUZZ_FORMATS)
  set(name ${format}_fuzz)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE
    -fsanitize=fuzzer,${SMPLSYNTH_FUZZ_SANITIZERS} ${SMPLSYNTH_FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${SMPLSYNTH_FUZZ_SANITIZERS})
  target_link_libraries(${name} PRIVATE smplsynth)
endforeach()

# The command-line tool is not fuzzed; keep it out of this build's default target so that
# `cmake --build build/fuzz` builds (and instruments) only what the fuzzers need.
set_target_properties(smplsynth_cli smplsynth-cli PROPERTIES EXCLUDE_FROM_ALL ON)

# Regression check: every committed seed once (-runs=0), with no fuzzing. Run it with
# `ctest --test-dir build/fuzz/tests/fuzz`, or `tools/fuzz.sh --regress` (which also builds).
enable_testing()
foreach(format IN LISTS SMPLSYNTH_FUZZ_FORMATS)
  add_test(NAME ${format}_fuzz_regress
           COMMAND ${format}_fuzz -runs=0 -rss_limit_mb=2048 -timeout=25
                   ${SMPLSYNTH_FUZZ_SEEDS_${format}})
endforeach()
