#!/usr/bin/env python3
"""Thesis Table 6.9 and Figure 6.9: runs bench_continuous_output, keeps its table
(docs/continuous_output/table.txt), its rows (table.csv) and draws the
work-precision diagram, mean output error against time per call
(work_precision.png, needs Debian's python3-matplotlib)."""
import argparse
import csv
import os
import subprocess
import sys


def plot(rows, path):
    try:
        import matplotlib
    except ImportError:
        print("no plot: matplotlib is missing (Debian: apt-get install python3-matplotlib)")
        return False
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for method in ["radau1", "gl2", "radau3", "gl4", "radau5", "gl6"]:
        pts = sorted((float(r["output_error"]), float(r["us"])) for r in rows if r["method"] == method)
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=method)
    ax.invert_xaxis()  # more precise to the right, as in the thesis
    ax.set_xlabel("mean relative error of the 1000 outputs")
    ax.set_ylabel("time per call with sensitivities (us)")
    ax.set_title("Kite DAE, position at 1 kHz by continuous output")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return True


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--build", required=True, help="native build folder")
    p.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "docs", "continuous_output"))
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    csv_path = os.path.join(a.out, "table.csv")
    table = subprocess.run([os.path.join(a.build, "bench", "bench_continuous_output"), csv_path],
                           check=True, capture_output=True, text=True).stdout
    sys.stdout.write(table)
    with open(os.path.join(a.out, "table.txt"), "w") as f:
        f.write(table)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    if plot(rows, os.path.join(a.out, "work_precision.png")):
        print("wrote", os.path.join(a.out, "work_precision.png"))


if __name__ == "__main__":
    main()
