#!/usr/bin/python3
"""Draw a training run's learning curve: PMD x 1e4 at full resolution against steps and hours.

Reads RUN/eval.csv as tools/npt/train.py writes it with --eval-every (step, seconds of training,
one pmd_<split>_x1e4 column per evaluated split) and writes a PNG with two panels, PMD against
steps and against hours of training, on a log scale, with the identity-unchanged baseline and
the goal lines when given. Needs Debian's python3-matplotlib.

  /usr/bin/python3 tools/npt/plot_curve.py RUN/eval.csv --out docs/images/learning-curve.png \
      [--baseline test-seen=485.37 --baseline test-unseen=524.79] [--goal test-seen=20 ...]
"""

import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_curve(path):
    """-> steps, hours, {split: [pmd x 1e4, ...]}"""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no evaluations (train.py writes one per --eval-every steps)")
    splits = [k[len("pmd_"):-len("_x1e4")] for k in rows[0] if k.startswith("pmd_") and k.endswith("_x1e4")]
    if not splits:
        raise ValueError(f"{path}: expected pmd_<split>_x1e4 columns, got {list(rows[0])}")
    steps = [int(r["step"]) for r in rows]
    hours = [float(r["seconds"]) / 3600 for r in rows]
    return steps, hours, {s: [float(r[f"pmd_{s}_x1e4"]) for r in rows] for s in splits}


def named_values(pairs, option):
    values = {}
    for pair in pairs or []:
        name, _, value = pair.partition("=")
        try:
            values[name] = float(value)
        except ValueError:
            raise ValueError(f"{option} {pair!r}: expected SPLIT=NUMBER") from None
    return values


def main():
    ap = argparse.ArgumentParser(description="Plot RUN/eval.csv (see the module docstring).")
    ap.add_argument("eval_csv")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--title", default="NPT on the default body: PMD x 1e4 at full resolution")
    ap.add_argument("--baseline", action="append", help="SPLIT=PMD of the identity left unchanged")
    ap.add_argument("--goal", action="append", help="SPLIT=PMD to reach")
    args = ap.parse_args()
    try:
        steps, hours, curves = read_curve(args.eval_csv)
        baselines, goals = named_values(args.baseline, "--baseline"), named_values(args.goal, "--goal")
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{ap.prog}: error: {e}")

    figure, panels = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for panel, x, label in ((panels[0], steps, "training steps (batch 8)"), (panels[1], hours, "hours of training")):
        for colour, (split, values) in zip(colours, curves.items()):
            panel.plot(x, values, color=colour, label=split)
            if split in baselines:
                panel.axhline(baselines[split], color=colour, linestyle=":", linewidth=1,
                              label=f"{split}: identity unchanged")
            if split in goals:
                panel.axhline(goals[split], color=colour, linestyle="--", linewidth=1, label=f"{split}: goal")
        panel.set_xlabel(label)
        panel.set_yscale("log")
        panel.grid(True, which="both", alpha=0.3)
    panels[0].set_ylabel("PMD x 1e4 (m²)")
    panels[1].legend(fontsize=8)
    figure.suptitle(args.title)
    figure.tight_layout()
    figure.savefig(args.out, dpi=100)
    print(f"wrote {args.out}: {len(steps)} evaluations, last at step {steps[-1]} "
          f"({hours[-1]:.2f} h): " + ", ".join(f"{s} {v[-1]:.2f}" for s, v in curves.items()))


if __name__ == "__main__":
    main()
