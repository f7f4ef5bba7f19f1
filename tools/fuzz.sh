#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` CMake preset, clang++-14) and runs each over its seed
# corpus in tests/fuzz/corpus/<format>/.
#
#   tools/fuzz.sh              fuzz each target for ${FUZZ_SECONDS:-60} s over a temporary copy
#                              of its corpus (the committed corpus never grows); fails if any
#                              target crashes, leaks, times out or runs out of memory.
#   tools/fuzz.sh --regress    run each target once over every committed seed (-runs=0) and
#                              over tests/fuzz/crashes/<target>/ if present: a quick regression check.
#   tools/fuzz.sh TARGET...    only these targets (npy_fuzz, npz_fuzz, pickle_fuzz, ranges_fuzz,
#                              manifest_fuzz, mesh_fuzz, exr_fuzz, torch_fuzz, hdf5_fuzz).
#
# Environment: FUZZ_SECONDS (default 60), FUZZ_JOBS (parallel fuzzing processes per target,
# default 1), FUZZ_RSS_MB (default 2048), FUZZ_BUILD_DIR (default build/fuzz), FUZZ_NO_BUILD=1
# to skip the build. Reproducers of crashes are kept in tests/fuzz/crashes/<target>/ (ignored by git).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

mode=fuzz
targets=()
for arg in "$@"; do
  case "$arg" in
    --regress) mode=regress ;;
    -h|--help) sed -n '2,18p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $arg" >&2; exit 2 ;;
    *) targets+=("$arg") ;;
  esac
done
if [[ ${#targets[@]} -eq 0 ]]; then targets=(npy_fuzz npz_fuzz pickle_fuzz ranges_fuzz manifest_fuzz mesh_fuzz exr_fuzz torch_fuzz hdf5_fuzz); fi

seconds="${FUZZ_SECONDS:-60}"
jobs="${FUZZ_JOBS:-1}"
rss_mb="${FUZZ_RSS_MB:-2048}"
build_dir="${FUZZ_BUILD_DIR:-build/fuzz}"

if [[ "${FUZZ_NO_BUILD:-0}" != 1 ]]; then
  if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
    if [[ "$build_dir" == build/fuzz ]]; then
      cmake --preset fuzz >/dev/null
    else
      cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_COMPILER=clang++-14 -DSMPLSYNTH_FUZZ=ON -DSMPLSYNTH_TESTS=OFF >/dev/null
    fi
  fi
  cmake --build "$build_dir" --target "${targets[@]}"
fi

# Leaks count as failures; UBSan findings already abort (-fno-sanitize-recover=all). A failed
# allocation returns null, as malloc does: libhdf5 asks calloc for 1.7e18 bytes on some damaged
# files and handles the failure (an hdf5_fuzz finding); the RSS limit still bounds what is used.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1:allocator_may_return_null=1}"
# Leaks inside libraries we cannot fix (each with its finding in the file) are not ours.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

scratch="$(mktemp -d "${TMPDIR:-/tmp}/smplsynth-fuzz.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT

failed=()
for target in "${targets[@]}"; do
  binary="$build_dir/tests/fuzz/$target"
  format="${target%_fuzz}"
  corpus="tests/fuzz/corpus/$format"
  dict="tests/fuzz/$format.dict"
  crashes="tests/fuzz/crashes/$target"
  if [[ ! -x "$binary" ]]; then echo "fuzz.sh: $binary is not built" >&2; exit 1; fi
  if [[ ! -d "$corpus" ]]; then echo "fuzz.sh: no corpus $corpus" >&2; exit 1; fi
  # The shipped range tables are seeds where they live (tests/fuzz/CMakeLists.txt says why).
  seeds=("$corpus")
  if [[ "$format" == ranges ]]; then seeds+=(ranges); fi
  # Inputs up to 8 KiB (npy: 2 KiB), or as long as the corpus's largest seed: libFuzzer cuts
  # every input to -max_len, so a shorter limit would fuzz only truncated copies of the seeds.
  max_len=8192
  if [[ "$format" == npy ]]; then max_len=2048; fi
  largest=$(find "${seeds[@]}" -type f -printf '%s\n' | sort -n | tail -n 1)
  if [[ -n "$largest" && "$largest" -gt "$max_len" ]]; then max_len=$largest; fi
  dict_flag=()
  if [[ -f "$dict" ]]; then dict_flag=("-dict=$dict"); fi
  log="$scratch/$target.log"

  if [[ "$mode" == regress ]]; then
    inputs=("${seeds[@]}")
    if [[ -d "$crashes" ]] && compgen -G "$crashes/*" >/dev/null; then inputs+=("$crashes"); fi
    echo "== $target: every seed in ${inputs[*]} once"
    if "$binary" -runs=0 -rss_limit_mb="$rss_mb" -timeout=25 "${inputs[@]}" >"$log" 2>&1; then
      grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true
    else
      tail -n 40 "$log" >&2
      failed+=("$target")
    fi
    continue
  fi

  work="$scratch/$target-corpus"
  mkdir -p "$work" "$crashes"
  for seed in "${seeds[@]}"; do cp -R "$seed/." "$work/"; done
  echo "== $target: ${seconds} s over a copy of $corpus"
  parallel=()
  if [[ "$jobs" -gt 1 ]]; then parallel=("-jobs=$jobs" "-workers=$jobs"); fi
  status=0
  "$binary" "$work" -max_total_time="$seconds" -rss_limit_mb="$rss_mb" -timeout=25 \
    -max_len="$max_len" -print_final_stats=1 -artifact_prefix="$crashes/" "${dict_flag[@]}" "${parallel[@]}" \
    >"$log" 2>&1 || status=$?
  # With -jobs, libFuzzer writes each job's log to fuzz-<n>.log in the working directory.
  if compgen -G "fuzz-*.log" >/dev/null; then cat fuzz-*.log >>"$log"; rm -f fuzz-*.log; fi
  grep -E '^#[0-9]+[[:space:]]+DONE|^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" || true
  if [[ $status -ne 0 ]] || grep -qE '^==[0-9]+==ERROR|^SUMMARY: |runtime error:|deadly signal' "$log"; then
    grep -E -A 30 '^==[0-9]+==ERROR|runtime error:|deadly signal|Test unit written' "$log" | head -n 80 >&2 || true
    echo "fuzz.sh: $target failed (exit $status); reproducer(s) in $crashes/, log kept at $crashes/last.log" >&2
    cp "$log" "$crashes/last.log"
    failed+=("$target")
  fi
  rmdir "$crashes" 2>/dev/null || true
done
rmdir tests/fuzz/crashes 2>/dev/null || true

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "fuzz.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz.sh: all passed (${targets[*]})"
