#!/usr/bin/env bash
# Compare smplsynth's batched SMPL forward pass (LBS) with a PyTorch peer
# (tools/bench/torch_lbs.py, smplx-style LBS on Debian's python3-torch).
#
# Usage: tools/bench/lbs_vs_torch.sh [--batch B] [--threads T]     (defaults: 64, 2)
# Environment:
#   SMPLSYNTH         the smplsynth binary (default build/release/smplsynth)
#   PYTHON            interpreter with Debian's torch (default /usr/bin/python3)
# torch uses the system BLAS; `tools/dev.sh bench` installs OpenBLAS (libopenblas0-pthread) so the
# peer runs on an optimised BLAS, as in the measurement of docs/design.md §7.
# Prints both bodies/s figures and ratio=X.X (C++ / PyTorch).
set -euo pipefail

batch=64
threads=2
usage() { echo "usage: $0 [--batch B] [--threads T]" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --batch) [[ $# -ge 2 ]] || usage; batch="$2"; shift 2 ;;
        --batch=*) batch="${1#*=}"; shift ;;
        --threads) [[ $# -ge 2 ]] || usage; threads="$2"; shift 2 ;;
        --threads=*) threads="${1#*=}"; shift ;;
        -h|--help) usage ;;
        *) echo "$0: unknown argument: $1" >&2; usage ;;
    esac
done
[[ "$batch" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --batch must be a positive integer, got '$batch'" >&2; exit 2; }
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --threads must be a positive integer, got '$threads'" >&2; exit 2; }

source "$(dirname "${BASH_SOURCE[0]}")/peer_setup.sh"

# Last 'bodies_per_s=N' line of a command's output.
extract() { sed -n 's/^bodies_per_s=\([0-9][0-9]*\)[[:space:]]*$/\1/p' | tail -n 1; }

echo "== smplsynth: $smplsynth bench lbs --batch $batch --threads $threads"
cpp_out="$("$smplsynth" bench lbs --batch "$batch" --threads "$threads")"
printf '%s\n' "$cpp_out"
cpp="$(printf '%s\n' "$cpp_out" | extract)"
[[ -n "$cpp" ]] || { echo "$0: error: no 'bodies_per_s=N' line in smplsynth's output" >&2; exit 1; }

echo "== torch: $python $here/torch_lbs.py --batch $batch --threads $threads"
torch_out="$("${torch_env[@]}" "$python" "$here/torch_lbs.py" --batch "$batch" --threads "$threads")"
printf '%s\n' "$torch_out"
tor="$(printf '%s\n' "$torch_out" | extract)"
[[ -n "$tor" && "$tor" -gt 0 ]] || { echo "$0: error: no usable 'bodies_per_s=N' line in torch_lbs.py's output" >&2; exit 1; }

echo "== summary (batch=$batch, threads=$threads)"
echo "smplsynth_bodies_per_s=$cpp"
echo "torch_bodies_per_s=$tor"
awk -v a="$cpp" -v b="$tor" 'BEGIN { printf "ratio=%.1f\n", a / b }'
