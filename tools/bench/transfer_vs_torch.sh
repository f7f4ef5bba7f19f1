#!/usr/bin/env bash
# Compare smplsynth's NPT transfer network (`smplsynth bench transfer`) with PyTorch running the
# same architecture (tools/bench/torch_transfer.py on tools/npt/npt_model.py, Debian's
# python3-torch), one after the other in the same run: full width (6,054,941 parameters), random
# weights, random 6890-vertex pairs, batches 1, 4 and 8.
#
# Usage: tools/bench/transfer_vs_torch.sh [--threads T] [--seconds S] [--variant V]
#                                         (defaults: 2, 3, original)
# Environment:
#   SMPLSYNTH   the smplsynth binary (default build/release/smplsynth)
#   PYTHON      interpreter with Debian's torch (default /usr/bin/python3)
# Prints both outputs, the machine's load before and after (the figures mean little on a busy
# machine), then seconds per pair, pairs/s per batch, peak memory of each, and
# ratio=X.X (PyTorch seconds per pair / smplsynth seconds per pair, batch 1).
set -euo pipefail

threads=2
seconds=3
variant=original
usage() { echo "usage: $0 [--threads T] [--seconds S] [--variant original|maxpool]" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --threads) [[ $# -ge 2 ]] || usage; threads="$2"; shift 2 ;;
        --threads=*) threads="${1#*=}"; shift ;;
        --seconds) [[ $# -ge 2 ]] || usage; seconds="$2"; shift 2 ;;
        --seconds=*) seconds="${1#*=}"; shift ;;
        --variant) [[ $# -ge 2 ]] || usage; variant="$2"; shift 2 ;;
        --variant=*) variant="${1#*=}"; shift ;;
        -h|--help) usage ;;
        *) echo "$0: unknown argument: $1" >&2; usage ;;
    esac
done
[[ "$threads" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --threads must be a positive integer, got '$threads'" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "$0: --seconds must be a number, got '$seconds'" >&2; exit 2; }
[[ "$variant" == original || "$variant" == maxpool ]] || { echo "$0: --variant must be original or maxpool" >&2; exit 2; }

source "$(dirname "${BASH_SOURCE[0]}")/peer_setup.sh"

# The value of the last 'KEY=number' line of some output.
value() { sed -n "s/^$1=\([0-9][0-9.]*\)[[:space:]]*\$/\1/p" | tail -n 1; }

echo "== load before: $(uptime)"
echo "== smplsynth: $smplsynth bench transfer --variant $variant --threads $threads --seconds $seconds"
cpp_out="$("$smplsynth" bench transfer --variant "$variant" --threads "$threads" --seconds "$seconds")"
printf '%s\n' "$cpp_out"

echo "== torch: $python $here/torch_transfer.py --variant $variant --threads $threads --seconds $seconds"
torch_out="$("${torch_env[@]}" "$python" "$here/torch_transfer.py" --variant "$variant" \
    --threads "$threads" --seconds "$seconds")"
printf '%s\n' "$torch_out"
echo "== load after: $(uptime)"

echo "== summary (variant=$variant, threads=$threads, V=6890)"
for side in smplsynth torch; do
    out="$cpp_out"; [[ "$side" == torch ]] && out="$torch_out"
    spp="$(printf '%s\n' "$out" | value seconds_per_pair)"
    rss="$(printf '%s\n' "$out" | value peak_rss_mb)"
    [[ -n "$spp" && -n "$rss" ]] || { echo "$0: error: no seconds_per_pair/peak_rss_mb line from $side" >&2; exit 1; }
    echo "${side}_seconds_per_pair=$spp"
    for b in 1 4 8; do
        echo "${side}_pairs_per_s_batch$b=$(printf '%s\n' "$out" | value "pairs_per_s_batch$b")"
    done
    echo "${side}_peak_rss_mb=$rss"
done
cpp="$(printf '%s\n' "$cpp_out" | value seconds_per_pair)"
tor="$(printf '%s\n' "$torch_out" | value seconds_per_pair)"
awk -v a="$tor" -v b="$cpp" 'BEGIN { printf "ratio=%.1f\n", a / b }'
