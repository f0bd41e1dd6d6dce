#!/usr/bin/env python3
"""Where the robustness test's failed trials are (Jagodnik 2010, sec. 4:
"most occurred when the difference between the initial joint angle and the
target joint angle was very small for one or both joints").

Reads DIR/table4_trials.csv written by `fesarm jagodnik2010` and prints, per
controller, the failure rate against the smaller of the two joints' movement
amplitudes |target - start| and against the weakest muscle's strength.
Usage: studies/jagodnik2010/robustness_failures.py studies/results/jagodnik2010/cmaes
"""
import csv
import sys
from collections import defaultdict


def main(directory):
    rows = [r for r in csv.DictReader(open(f"{directory}/table4_trials.csv")) if r["test"] == "robustness"]
    if not rows:
        sys.exit(f"{directory}/table4_trials.csv has no robustness rows")
    strengths = [k for k in rows[0] if k.startswith("strength_")]
    amp_bins = [(0, 5), (5, 10), (10, 20), (20, 61)]
    str_bins = [(0, 0.1), (0.1, 0.25), (0.25, 1.01)]
    print("| controller | trials | failed | failed, smaller joint amplitude "
          + " / ".join(f"{a}-{b}°" for a, b in amp_bins)
          + " | failed, weakest muscle " + " / ".join(f"{a}-{min(b, 1)}" for a, b in str_bins) + " |")
    print("|---|---|---|---|---|")
    by_controller = defaultdict(list)
    for r in rows:
        by_controller[r["controller"]].append(r)
    for c, rs in by_controller.items():
        def rate(select):
            sel = [r for r in rs if select(r)]
            f = sum(int(r["failed"]) for r in sel)
            return f"{f}/{len(sel)} ({100.0 * f / len(sel):.0f} %)" if sel else "-"

        def amp(r):
            return min(abs(float(r[f"target_phi{j}_deg"]) - float(r[f"start_phi{j}_deg"])) for j in (1, 2))

        def weakest(r):
            return min(float(r[k]) for k in strengths)

        failed = sum(int(r["failed"]) for r in rs)
        amp_cells = " / ".join(rate(lambda r, a=a, b=b: a <= amp(r) < b) for a, b in amp_bins)
        str_cells = " / ".join(rate(lambda r, a=a, b=b: a <= weakest(r) < b) for a, b in str_bins)
        print(f"| {c} | {len(rs)} | {failed} | {amp_cells} | {str_cells} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
