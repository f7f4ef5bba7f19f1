#!/usr/bin/env bash
# smplsynth developer entry point: installs what is missing, builds, and runs.
#
#   tools/dev.sh demo     build, then run the tool on the built-in default body and show the results
#   tools/dev.sh test     what CI runs: build release + MPI (warnings are errors) and ASan/UBSan, run
#                         every test in both, the fuzz corpora replayed under ASan; prints stage times
#   tools/dev.sh fuzz     build the libFuzzer targets and fuzz each for FUZZ_SECONDS (60) s
#   tools/dev.sh bench    the benchmarks next to their peers (tools/bench/): lbs, generate, transfer,
#                         train (tools/npt/train.py against its whole-mesh baseline),
#                         render (smplsynth bench render: 512x512 on 2 threads, raster and embree),
#                         python (`import smplsynth` beside the command and PyTorch), all
#   tools/dev.sh build    just configure and build the release preset
#
# Debian 12, as root (or with sudo). Packages come from Debian's archive, except one test tool from
# npm: the Khronos glTF Validator (gltf-validator), which Debian does not package. Idempotent: it
# installs only what is missing, and 'apt-get update' runs at most once.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."
JOBS=$(nproc)

# What each command needs from Debian. libjs-three: three.js, which the build copies into
# share/smplsynth/viewer for the check report's 3D viewer (docs/transfer.md).
BUILD_PACKAGES=(g++ cmake ninja-build ccache pkg-config libeigen3-dev libzip-dev libssl-dev libcli11-dev
  libgtest-dev libopenmesh-dev libpng-dev libtomlplusplus-dev libhdf5-dev nlohmann-json3-dev
  libopenexr-dev libembree-dev pybind11-dev python3-pybind11 python3-dev libjs-three)
# chromium and python3-websocket: the check report's page in a headless browser
# (tests/python/test_check_page.py).
TEST_PACKAGES=(python3-h5py python3-numpy python3-torch python3-pytest chromium python3-websocket)
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev libomp-14-dev)
MPI_PACKAGES=(openmpi-bin libopenmpi-dev)
BENCH_PACKAGES=(python3-torch python3-h5py libopenblas0-pthread)

log() { printf '\033[1m==> %s\033[0m\n' "$*" >&2; }

install_packages() {
  local missing=()
  for package in "$@"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q 'install ok installed' ||
      missing+=("$package")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  log "installing ${missing[*]}"
  if [ ! -f /tmp/.smplsynth-apt-updated ]; then
    $sudo apt-get update -qq >/dev/null
    touch /tmp/.smplsynth-apt-updated
  fi
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

# The Khronos glTF Validator for the gltf_validator test: npm's gltf-validator, a library (no
# command) that tests/gltf/validate.js runs under node. npm itself from Debian unless a node
# installation already brings it.
install_gltf_validator() {
  command -v npm >/dev/null || install_packages npm
  [ -d "$(npm root -g)/gltf-validator" ] && return 0
  log "installing gltf-validator (npm)"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo npm install -g --silent --no-audit --no-fund gltf-validator >/dev/null
}

# build_preset CONFIGURE [BUILD [CMAKE_ARG...]]: configure with one preset (and the arguments),
# build with another (default the same).
build_preset() {
  local preset=$1 build=${2:-$1}
  shift $(($# < 2 ? $# : 2))
  log "building ($build)"
  cmake --preset "$preset" "$@" >/dev/null
  cmake --build --preset "$build" -j "$JOBS"
}

# stage NAME COMMAND...: runs the command and keeps its wall-clock time for print_stages.
STAGES=()
stage() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  STAGES+=("$(printf '%-52s %5d s' "$name" $((SECONDS - start)))")
}
print_stages() {
  [ ${#STAGES[@]} -eq 0 ] && return 0
  log "stage times (wall clock; docs/building.md)"
  printf '  %s\n' "${STAGES[@]}" >&2
  [ -z "$FAILURES" ] || printf '%s' "$FAILURES" >&2
}

# run_ctest PRESET: ctest on the preset's build. When tests fail, the last lines of each failed
# test's output are kept for the end of the log (print_stages), where a CI summary that shows only
# the tail still names what failed and why.
FAILURES=""
run_ctest() {
  local preset=$1 dir=build/$1/Testing/Temporary
  ctest --preset "$preset" -j "$JOBS" && return 0
  local name
  while IFS=: read -r _ name; do
    FAILURES+="$(printf '\033[1m==> failed (%s): %s, its last lines\033[0m' "$preset" "$name")"$'\n'
    FAILURES+="$(awk -v test="$name" '
      /^[0-9]+\/[0-9]+ Test: / && substr($0, index($0, "Test: ") + 6) == test { inside = 1 }
      inside && /^Output:/ { getline; output = 1; next }
      output && /^<end of output>/ { exit }
      output { print }' "$dir/LastTest.log" | grep -v '^ *$' | tail -n 8)"$'\n'
  done < "$dir/LastTestsFailed.log"
  return 1
}

run_demo() {
  install_packages "${BUILD_PACKAGES[@]}" python3-numpy
  # Only what the demo runs: the command, the default body, the tables, two small programs and
  # the Python module.
  build_preset release demo
  local bin=build/release/smplsynth out=build/demo
  mkdir -p "$out"
  log "smplsynth model info   (no file: the built-in default body, made by the build)"
  "$bin" model info | head -11
  log "smplsynth generate --preset npt   (the NPT protocol on the default body: 30 identities x 800 poses, 4144 triplets, ~1 GB)"
  "$bin" generate --preset npt --out "$out/npt" --force
  log "smplsynth verify   (schema, checksums, and 8 samples regenerated bit for bit)"
  "$bin" verify "$out/npt"
  log "what is in it: $out/npt/manifest.json, dataset.h5, <split>/shard-*.h5 (docs/format.md)"
  ls -l "$out/npt" "$out/npt/train"
  log "examples/read_shard: one test-unseen triplet through dataset.h5 (the C++ reader API)"
  build/release/examples/read_shard "$out/npt/dataset.h5" test-unseen 0
  log "import smplsynth: the same triplet made in-process from the plan alone, no dataset read (docs/python.md)"
  PYTHONPATH=build/release/python /usr/bin/python3 -c 'import smplsynth
item = smplsynth.Triplets(preset="npt", split="test-unseen")[0]
print("sample 0: identity %d in pose %d, pose mesh %d in pose %d, target %d in pose %d"
      % (*item["identity"]["index"], *item["pose"]["index"], *item["target"]["index"]))
target = item["target"]["vertices"]
low, high = target.min(axis=0), target.max(axis=0)
print("  target  : centre (%g, %g, %g) m, height %g m" % (*(low + high) / 2, high[1] - low[1]))'
  log "the npt-obj layout NPT-family code reads: id{i}_{p}.obj and the triplet lists"
  "$bin" generate --layout npt-obj --identities 3 --poses 4 --triplets 5 --out "$out/npt-obj" --force
  ls "$out/npt-obj"
  head -3 "$out/npt-obj/train_list_obj.txt"
  log "smplsynth ranges validate ranges/npt-code.toml --samples 200   (on the default body)"
  "$bin" ranges validate ranges/npt-code.toml --samples 200 | tail -12
  log "the official .pkl layout, read in C++: smplsynth model info tests/data/tiny_model_py2.pkl"
  "$bin" model info tests/data/tiny_model_py2.pkl | head -9
  log "smplsynth bench lbs (random model of SMPL size, batch 64)"
  "$bin" bench lbs --batch 64 --seconds 2
  log "pictures of the default body: $out/*.png"
  build/release/tools/pictures/default_body_pictures "$out" build/release/share/smplsynth/default_body.npz
  log "smplsynth check: the shipped NPT weights (weights/, docs/weights.md) against the identity-unchanged and skeleton baselines, with D.3, on the test splits of $out/npt"
  "$bin" check --weights weights/npt-default-body.pt --data "$out/npt" --report "$out/check"
  log "the report: $out/check/check.md, check.json, contact_sheet.png, error_map_<split>.png/.ply"
}

# Two builds cover what CI checks (docs/building.md): `ci` is the release build with MPI compiled in
# (the command behaves as the plain one unless mpirun started it) and -Werror, so its tests are the
# release tests plus those under mpirun; `asan` runs the same tests, and the fuzz corpora through
# the fuzz targets, under AddressSanitizer + UBSan.
run_tests() {
  install_packages "${BUILD_PACKAGES[@]}" "${TEST_PACKAGES[@]}" "${MPI_PACKAGES[@]}"
  install_gltf_validator
  trap print_stages EXIT
  stage "build: release + MPI (ci)" build_preset ci
  log "tests (release + MPI: every test, generate under mpirun too)"
  stage "tests: release + MPI" run_ctest ci
  # The sanitizer build takes the default body and animal the ci build made (CMakeLists.txt says
  # why).
  stage "build: ASan + UBSan (asan)" build_preset asan asan \
    -DSMPLSYNTH_DEFAULT_BODY_FROM="$PWD/build/ci/share/smplsynth/default_body.npz" \
    -DSMPLSYNTH_DEFAULT_ANIMAL_FROM="$PWD/build/ci/share/smplsynth/default_animal.npz"
  log "tests (AddressSanitizer + UBSan; the fuzz corpora replayed)"
  stage "tests: ASan + UBSan, fuzz corpora replayed" run_ctest asan
}

run_bench() {
  local which=${1:-all}
  install_packages "${BUILD_PACKAGES[@]}" "${BENCH_PACKAGES[@]}" python3-numpy
  build_preset release
  case "$which" in
    lbs | all) tools/bench/lbs_vs_torch.sh ;;&
    generate | all) tools/bench/generate_vs_numpy.sh ;;&
    transfer | all) tools/bench/transfer_vs_torch.sh ;;&
    train | all) tools/bench/train_vs_baseline.sh ;;&
    python | all) tools/bench/python_vs_cli.sh ;;&
    render | all)
      log "smplsynth bench render (512x512, 2 threads; the budget is 20 ms per view; load: $(uptime | sed 's/.*load/load/'))"
      build/release/smplsynth bench render --size 512 --threads 2 --method raster
      ;;&
    lbs | generate | transfer | train | render | python | all) ;;
    *) echo "tools/dev.sh bench [lbs|generate|transfer|train|render|python|all]" >&2; exit 2 ;;
  esac
}

command=${1:-}
[ $# -gt 0 ] && shift
case "$command" in
  demo) run_demo ;;
  test) run_tests ;;
  fuzz)
    install_packages "${BUILD_PACKAGES[@]}" "${FUZZ_PACKAGES[@]}"
    tools/fuzz.sh "$@"
    ;;
  bench) run_bench "$@" ;;
  build)
    install_packages "${BUILD_PACKAGES[@]}"
    build_preset release
    ;;
  *)
    sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
    ;;
esac
