#!/usr/bin/env bash
# Training cost of tools/npt/train.py as it trains now (vertex subsets, the split in memory),
# against the trainer as it was when issue 15 asked for a 20x cheaper one (commit 2738ffc: whole
# meshes through a DataLoader, torch's default thread settings; read from git history), and
# against today's trainer on whole meshes (`--points 0`, the conservative baseline), one after the
# other in the same run, on the same data, at the same widths, batch and threads. The three sides
# alternate for --rounds rounds and each side's median rate is compared: this machine's speed
# swings by 2x from one minute to the next (docs/performance.md), so one round decides little.
#
# Usage: tools/bench/train_vs_baseline.sh [--quick] [--widths W] [--threads T] [--steps N]
#                                         [--baseline-steps M] [--rounds R] [--data DIR]
#                                         [-- TRAIN_OPTIONS...]
#   defaults: widths 32,64,128, 2 threads, 300 steps (baselines 30), 3 rounds, a fresh
#             `generate --preset npt`
#   --quick   a tiny dataset, a few steps, one round (what the test runs; the figures mean little)
#   TRAIN_OPTIONS go to the new side only (e.g. --points 1023)
# Environment:
#   SMPLSYNTH   the smplsynth binary (default build/release/smplsynth)
#   PYTHON      interpreter with Debian's torch (default /usr/bin/python3)
# Prints the runs' rate lines, the machine's load before and after, then each side's rates by
# round and filed_triplets_per_s= (omitted, with a note, outside a git clone),
# baseline_triplets_per_s=, new_triplets_per_s= (medians over the rounds), ratio=X.X (new / as
# filed, or new / whole meshes without git history) and ratio_whole_meshes=X.X: trained triplets
# a second, the current trainer's timed over the steps after the first, the filed one's as its own
# last progress line gives it (mean over its steps).
set -euo pipefail

widths=32,64,128
threads=2
steps=300
baseline_steps=30
rounds=3
data=""
quick=0
extra=()
usage() { echo "usage: $0 [--quick] [--widths W] [--threads T] [--steps N] [--baseline-steps M] [--rounds R] [--data DIR] [-- TRAIN_OPTIONS...]" >&2; exit 2; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) quick=1; steps=6; baseline_steps=3; rounds=1; shift ;;
        --widths) [[ $# -ge 2 ]] || usage; widths="$2"; shift 2 ;;
        --threads) [[ $# -ge 2 ]] || usage; threads="$2"; shift 2 ;;
        --steps) [[ $# -ge 2 ]] || usage; steps="$2"; shift 2 ;;
        --baseline-steps) [[ $# -ge 2 ]] || usage; baseline_steps="$2"; shift 2 ;;
        --rounds) [[ $# -ge 2 ]] || usage; rounds="$2"; shift 2 ;;
        --data) [[ $# -ge 2 ]] || usage; data="$2"; shift 2 ;;
        --) shift; extra=("$@"); break ;;
        -h|--help) usage ;;
        *) echo "$0: unknown argument: $1" >&2; usage ;;
    esac
done
for n in "$threads" "$steps" "$baseline_steps" "$rounds"; do
    [[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "$0: --threads, --steps and --rounds take positive integers, got '$n'" >&2; exit 2; }
done
[[ "$steps" -ge 2 && "$baseline_steps" -ge 2 ]] || { echo "$0: each side needs at least 2 steps (the first is not timed)" >&2; exit 2; }

source "$(dirname "${BASH_SOURCE[0]}")/peer_setup.sh"
train="$here/../npt/train.py"
scratch="$(mktemp -d "${TMPDIR:-/tmp}/smplsynth-train-bench.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT

if [[ -z "$data" ]]; then
    data="$scratch/data"
    if [[ "$quick" == 1 ]]; then
        "$smplsynth" generate --out "$data" --identities 3 --poses 4 --triplets 16 --quiet
    else
        "$smplsynth" generate --preset npt --out "$data" --quiet
    fi
fi

# The value of the rate line of a train.py run: "rate: X triplets/s (...)".
rate() { sed -n 's/^rate: \([0-9][0-9.]*\) triplets\/s.*/\1/p' | tail -n 1; }
common=("$data" --widths "$widths" --threads "$threads" --save-every 0 --print-every 0 --epochs 1000)

# The trainer of commit $filed, with the two modules it imported, as it ran then.
filed=2738ffc
repo="$here/../.."
have_filed=0
if git -C "$repo" cat-file -e "$filed^{commit}" 2>/dev/null; then
    have_filed=1
    mkdir -p "$scratch/filed/tools/npt" "$scratch/filed/examples"
    for file in tools/npt/train.py tools/npt/npt_model.py examples/torch_dataset.py; do
        git -C "$repo" show "$filed:$file" > "$scratch/filed/$file"
    done
fi

# One run of each side; appends its rate to filed_rates, base_rates and new_rates.
filed_rates=() base_rates=() new_rates=()
run_round() {
    local round=$1 out s
    if [[ "$have_filed" == 1 ]]; then
        echo "== round $round, as filed: train.py of $filed --max-steps $baseline_steps (widths $widths, $threads threads, batch 8)"
        out="$("$python" "$scratch/filed/tools/npt/train.py" "$data" --out "$scratch/filed/run$round" \
            --widths "$widths" --threads "$threads" --batch 8 --epochs 1000 --save-every 0 \
            --print-every 1 --max-steps "$baseline_steps")"
        s="$(printf '%s\n' "$out" | sed -n 's/.*(\([0-9][0-9.]*\) s\/step).*/\1/p' | tail -n 1)"
        [[ -n "$s" ]] || { echo "$0: error: the filed trainer printed no s/step" >&2; exit 1; }
        filed_rates+=("$(awk -v s="$s" 'BEGIN { printf "%.2f", 8 / s }')")
        echo "rate: ${filed_rates[-1]} triplets/s ($s s/step, its mean over $baseline_steps steps)"
    fi
    echo "== round $round, baseline: train.py --points 0 --max-steps $baseline_steps (widths $widths, $threads threads)"
    out="$("${torch_env[@]}" "$python" "$train" "${common[@]}" --out "$scratch/baseline$round" \
        --points 0 --max-steps "$baseline_steps")"
    printf '%s\n' "$out" | grep -E '^(NPT|rate)'
    base_rates+=("$(printf '%s\n' "$out" | rate)")
    echo "== round $round, new: train.py ${extra[*]} --max-steps $steps"
    out="$("${torch_env[@]}" "$python" "$train" "${common[@]}" --out "$scratch/new$round" \
        --max-steps "$steps" "${extra[@]}")"
    printf '%s\n' "$out" | grep -E '^(NPT|rate)'
    new_rates+=("$(printf '%s\n' "$out" | rate)")
    [[ -n "${base_rates[-1]}" && -n "${new_rates[-1]}" ]] || { echo "$0: error: a run printed no rate line" >&2; exit 1; }
}
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) }'; }

echo "== load before: $(uptime)"
[[ "$have_filed" == 1 ]] || echo "== as filed: skipped (no git history of commit $filed here; the ratio is against whole meshes)"
for ((round = 1; round <= rounds; round++)); do run_round "$round"; done
echo "== load after: $(uptime)"
[[ "$have_filed" == 1 ]] && echo "rates by round: as filed ${filed_rates[*]}"
echo "rates by round: baseline ${base_rates[*]}; new ${new_rates[*]}"

filed_rate=""
[[ "$have_filed" == 1 ]] && filed_rate="$(median "${filed_rates[@]}")" && echo "filed_triplets_per_s=$filed_rate"
base="$(median "${base_rates[@]}")"
new="$(median "${new_rates[@]}")"
echo "baseline_triplets_per_s=$base"
echo "new_triplets_per_s=$new"
awk -v a="$new" -v b="${filed_rate:-$base}" 'BEGIN { printf "ratio=%.1f\n", a / b }'
awk -v a="$new" -v b="$base" 'BEGIN { printf "ratio_whole_meshes=%.1f\n", a / b }'
