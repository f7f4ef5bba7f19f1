#!/usr/bin/env bash
# Compare smplsynth's dataset generation with a numpy peer: a re-creation of the NPT authors'
# released generator (tools/bench/npt_numpy_generator.py: one body at a time through a numpy SMPL
# forward pass, each mesh written as an OBJ by Python write loops; docs/design.md §6).
#
# Usage: tools/bench/generate_vs_numpy.sh [--count N] [--triplets N] [--threads T] [--out DIR]
#   --count     meshes both sides make in the npt-obj comparison (default 2000)
#   --triplets  triplets of the h5 run (default 4000)
#   --threads   threads of both (default 2)
#   --out       folder under which both write their temporary output (default: $TMPDIR or /tmp);
#               the peer's OBJ files take about 0.45 MB per mesh
# Environment:
#   SMPLSYNTH   the smplsynth binary (default build/release/smplsynth)
#   PYTHON      interpreter with numpy (default /usr/bin/python3)
#   MODEL       SMPL-layout npz the peer reads (default: the default body installed beside
#               SMPLSYNTH, share/smplsynth/default_body.npz, the body smplsynth uses)
# Prints, for the npt-obj layout, both sides' meshes/s two ways and their ratios:
#   written: until the last file is handed to the kernel (the page cache), which is how the
#            authors' generator runs and measures itself: ratio=X.X, the like-for-like figure;
#   synced:  until every byte is on disk (smplsynth syncs as part of its run; the peer is timed
#            to an os.sync() after its last file): ratio_synced=X.X, bounded by the disk;
# then smplsynth's triplets/s for the h5 layout (synced).
set -euo pipefail

count=2000
triplets=4000
threads=2
out="${TMPDIR:-/tmp}"
usage() { echo "usage: $0 [--count N] [--triplets N] [--threads T] [--out DIR]" >&2; exit 2; }
die() { echo "$0: error: $*" >&2; exit 1; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --count|--triplets|--threads|--out)  # sets the variable of the same name
            [[ $# -ge 2 ]] || usage
            declare "${1#--}=$2"; shift 2 ;;
        --count=*|--triplets=*|--threads=*|--out=*)
            opt="${1%%=*}"; declare "${opt#--}=${1#*=}"; shift ;;
        -h|--help) usage ;;
        *) echo "$0: unknown argument: $1" >&2; usage ;;
    esac
done
for name in count triplets threads; do
    [[ "${!name}" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --$name must be a positive integer, got '${!name}'" >&2; usage; }
done
[[ -d "$out" && -w "$out" ]] || { echo "$0: --out must be a writable folder, got '$out'" >&2; usage; }

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
smplsynth="${SMPLSYNTH:-build/release/smplsynth}"
python="${PYTHON:-/usr/bin/python3}"
model="${MODEL:-$(dirname "$smplsynth")/share/smplsynth/default_body.npz}"

if [[ ! -x "$smplsynth" ]]; then
    echo "$0: error: smplsynth binary not found or not executable: $smplsynth" >&2
    echo "  build it first (release build), or point SMPLSYNTH at it" >&2
    exit 1
fi
[[ -f "$model" ]] || die "model npz not found: $model (set MODEL)"
"$python" -c 'import numpy' 2>/dev/null || die "$python cannot import numpy (apt-get install python3-numpy)"

peer_dir="$(mktemp -d "$out/npt-numpy.XXXXXX")"
trap 'rm -rf "$peer_dir"' EXIT

# Last 'KEY=N' line of a command's output.
extract() { sed -n "s/^$1=\([0-9][0-9.]*\)[[:space:]]*\$/\1/p" | tail -n 1; }
positive() { awk -v x="$1" 'BEGIN { exit !(x > 0) }'; }

# Runs `smplsynth bench generate ARGS`, prints its output and keeps it in $bench_out.
run_smplsynth() {
    echo "== smplsynth: $smplsynth bench generate $*"
    bench_out="$("$smplsynth" bench generate "$@")" || die "'$smplsynth bench generate $*' failed"
    printf '%s\n' "$bench_out"
}

run_smplsynth --layout npt-obj --count "$count" --threads "$threads" --out "$out"
cpp_synced="$(printf '%s\n' "$bench_out" | extract meshes_per_s)"
cpp_written="$(printf '%s\n' "$bench_out" | extract written_meshes_per_s)"
positive "${cpp_synced:-0}" || die "no usable 'meshes_per_s=N' line in smplsynth's output"
positive "${cpp_written:-0}" || die "no usable 'written_meshes_per_s=N' line in smplsynth's output"

# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE may be set on this machine so that old OpenBLAS builds stay
# correct; they slow a current OpenBLAS down, so the peer runs with both unset, at its best (as
# lbs_vs_torch.sh does for PyTorch).
peer=(env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$python" "$here/npt_numpy_generator.py"
      --model "$model" --out "$peer_dir" --count "$count" --threads "$threads")
echo "== numpy peer: ${peer[*]}"
peer_out="$("${peer[@]}")"
printf '%s\n' "$peer_out"
peer_written="$(printf '%s\n' "$peer_out" | extract meshes_per_s)"
peer_synced="$(printf '%s\n' "$peer_out" | extract synced_meshes_per_s)"
peer_bodies="$(printf '%s\n' "$peer_out" | extract bodies_per_s)"
positive "${peer_written:-0}" || die "no usable 'meshes_per_s=N' line in the peer's output"
positive "${peer_synced:-0}" || die "no usable 'synced_meshes_per_s=N' line in the peer's output"
rm -rf "$peer_dir"

run_smplsynth --layout h5 --count "$triplets" --threads "$threads" --out "$out"
cpp_triplets="$(printf '%s\n' "$bench_out" | extract triplets_per_s)"
positive "${cpp_triplets:-0}" || die "no usable 'triplets_per_s=N' line in smplsynth's output"

echo "== summary (npt-obj: $count meshes; h5: $triplets triplets; threads=$threads)"
echo "smplsynth_written_meshes_per_s=$cpp_written"
echo "numpy_written_meshes_per_s=$peer_written"
echo "smplsynth_synced_meshes_per_s=$cpp_synced"
echo "numpy_synced_meshes_per_s=$peer_synced"
echo "numpy_bodies_per_s=$peer_bodies"
awk -v a="$cpp_synced" -v b="$peer_synced" 'BEGIN { printf "ratio_synced=%.1f\n", a / b }'
awk -v a="$cpp_written" -v b="$peer_written" 'BEGIN { printf "ratio=%.1f\n", a / b }'
echo "smplsynth_triplets_per_s=$cpp_triplets"
