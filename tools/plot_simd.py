#!/usr/bin/python3
"""Draws the SIMD width comparison from the CSV that `lanes bench-simd` writes.

Usage:
    /usr/bin/python3 tools/plot_simd.py simd.csv [--title TEXT] [--out PREFIX]

Writes PREFIX.png and PREFIX.svg (PREFIX defaults to the CSV's path without ".csv"): a group of
bars per ray kind and kernel, a bar per SIMD target (and one for Embree where the CSV has
Embree figures, as `lanes_bench --simd-table` writes them), in Mrays/s.

Needs matplotlib (Debian: python3-matplotlib, in the Makefile's PACKAGES). Run it with
Debian's /usr/bin/python3: a `python3` found first on PATH may be another installation
without matplotlib.

Why bench-simd does not run this itself: the lanes binary does not know where its source
tree (and so this script) is, a benchmark should not fail or change its output because
Python or matplotlib is missing, and drawing is a step of its own that can be redone from a
kept CSV without re-measuring. bench-simd prints the command line to run instead.
"""

import argparse
import csv
import math
import os
import sys

KINDS = ["primary", "shadow", "diffuse"]
KERNELS = ["single", "packet4", "packet8", "packet16", "hybrid"]


def read_rows(path):
    """The CSV's rows as dicts, numbers parsed (NaN where empty)."""
    def number(text):
        return float(text) if text not in ("", None) else math.nan

    with open(path, newline="") as f:
        rows = []
        for r in csv.DictReader(f):
            rows.append({
                "kind": r["kind"],
                "target": r["target"],
                "lanes": int(r["lanes"]),
                "kernel": r["kernel"],
                "mrays_per_s": number(r["mrays_per_s"]),
                "embree_mrays_per_s": number(r.get("embree_mrays_per_s", "")),
            })
    return rows


def chart_data(rows):
    """(groups, series, values): groups are (kind, kernel) in table order, series the targets
    in first-seen order (plus "embree"), values[series][group] in Mrays/s (NaN: no bar)."""
    targets = []
    for r in rows:
        if (r["target"], r["lanes"]) not in targets:
            targets.append((r["target"], r["lanes"]))
    kinds = [k for k in KINDS if any(r["kind"] == k for r in rows)]
    kinds += sorted({r["kind"] for r in rows} - set(kinds))
    kernels = [k for k in KERNELS if any(r["kernel"] == k for r in rows)]
    kernels += sorted({r["kernel"] for r in rows} - set(kernels))
    groups = [(kind, kernel) for kind in kinds for kernel in kernels
              if any(r["kind"] == kind and r["kernel"] == kernel for r in rows)]
    by_key = {(r["kind"], r["kernel"], r["target"]): r for r in rows}
    series = ["%s (%d lanes)" % (t, lanes) if lanes > 1 else t for t, lanes in targets]
    values = [[by_key[(k, n, t)]["mrays_per_s"] if (k, n, t) in by_key else math.nan for k, n in groups]
              for t, _ in targets]
    embree = [math.nan] * len(groups)
    for i, (k, n) in enumerate(groups):
        for r in rows:
            if r["kind"] == k and r["kernel"] == n and not math.isnan(r["embree_mrays_per_s"]):
                embree[i] = r["embree_mrays_per_s"]
    if any(not math.isnan(v) for v in embree):
        series.append("embree")
        values.append(embree)
    return groups, series, values


def draw(groups, series, values, title, prefix):
    import matplotlib
    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt

    # Fixed ids and no date in the SVG, so that the same CSV gives the same file; its text
    # stays text (searchable, drawn in the reader's fonts) rather than outlines.
    plt.rcParams["svg.hashsalt"] = "lanes"
    plt.rcParams["svg.fonttype"] = "none"
    fig, ax = plt.subplots(figsize=(12.8, 6.4), dpi=100)
    count = len(series)
    width = 0.8 / max(count, 1)
    colors = plt.get_cmap("tab10").colors
    for s, name in enumerate(series):
        xs = [g + (s - (count - 1) / 2) * width for g in range(len(groups))]
        heights = [0 if math.isnan(v) else v for v in values[s]]
        ax.bar(xs, heights, width, label=name, color=colors[s % len(colors)])
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([kernel for _, kernel in groups], rotation=0, fontsize=9)
    # The ray kind under each run of its kernels, with a thin rule between runs.
    runs = []
    for i, (kind, _) in enumerate(groups):
        if runs and runs[-1][0] == kind:
            runs[-1][2] = i
        else:
            runs.append([kind, i, i])
    for kind, first, last in runs:
        ax.annotate("%s rays" % kind, xy=((first + last) / 2, 0), xycoords=("data", "axes fraction"),
                    xytext=(0, -28), textcoords="offset points", ha="center", va="top", fontsize=11)
        if first > 0:
            ax.axvline(first - 0.5, color="0.8", linewidth=0.8)
    ax.set_xlim(-0.5, len(groups) - 0.5)
    ax.set_ylabel("mrays/s")
    ax.set_title(title)
    ax.grid(axis="y", color="0.9")
    ax.set_axisbelow(True)
    ax.legend(frameon=False, fontsize=9)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    fig.tight_layout()
    fig.savefig(prefix + ".png", metadata={"Software": None})
    fig.savefig(prefix + ".svg", metadata={"Date": None})
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description="Draw lanes' SIMD width comparison from simd.csv.")
    parser.add_argument("csv", help="the CSV bench-simd wrote")
    parser.add_argument("--title", default="trace speed by simd target", help="chart title")
    parser.add_argument("--out", help="output path without extension (default: the CSV's)")
    args = parser.parse_args(argv)
    prefix = args.out or (args.csv[:-4] if args.csv.endswith(".csv") else args.csv)
    rows = read_rows(args.csv)
    if not rows:
        print("%s: no rows to draw" % args.csv, file=sys.stderr)
        return 1
    groups, series, values = chart_data(rows)
    draw(groups, series, values, args.title, prefix)
    print("wrote %s.png, %s.svg" % (prefix, prefix))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
