#!/usr/bin/python3
"""Per-stage modeled cycles of the RFM kernel (seed vs stream) at 20/96/573 matches, float, as a stacked
bar chart with the seed paper's Table 8 totals marked. Input: the CSV of rfm_hw_table --csv."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_MS = {20: 4.768, 96: 4.919, 573: 6.860}


def main(csv_path, png_path):
    rows = list(csv.DictReader(open(csv_path)))
    stages = []
    for r in rows:
        if r["stage"] not in stages:
            stages.append(r["stage"])
    bars = [("seed_table8", "seed", "seed model @ paper iterations"), ("ours", "seed", "seed arch (our runs)"),
            ("ours", "stream", "stream arch (our runs)")]
    sizes = sorted(PAPER_MS)
    fig, axes = plt.subplots(1, len(sizes), figsize=(13, 4.5), sharey=False)
    for ax, n in zip(axes, sizes):
        bottoms = [0.0] * len(bars)
        for stage in stages:
            heights = []
            for source, arch, _ in bars:
                ms = sum(int(r["cycles"]) for r in rows if r["source"] == source and r["arch"] == arch
                         and r["precision"] == "float" and int(r["matches"]) == n and r["stage"] == stage) / 2e5
                heights.append(ms)
            ax.bar(range(len(bars)), heights, bottom=bottoms, label=stage)
            bottoms = [b + h for b, h in zip(bottoms, heights)]
        ax.axhline(PAPER_MS[n], color="k", linestyle="--", linewidth=1, label="paper Table 8")
        ax.set_xticks(range(len(bars)))
        ax.set_xticklabels([b[2] for b in bars], rotation=20, fontsize=7)
        ax.set_title(f"{n} matches (float, 200 MHz)")
        ax.set_ylabel("modeled latency, ms")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"wrote {png_path}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
