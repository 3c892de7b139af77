#!/usr/bin/env python3
"""Bar chart of the peer benchmark's table (median ms per frame of VTK's GPU mapper, VTK's
fixed-point CPU mapper and volray, per configuration, one run): the README's picture.

  tools/figures/plot_vs_vtk.py TABLE.md OUT.png     (TABLE.md: the Markdown table vs_vtk.sh prints)
Needs matplotlib (pip install matplotlib); not used by the build or the tests.
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = []
for line in open(sys.argv[1]):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 4 or not cells[0].startswith("ct_"):
        continue
    kind, size, step = cells[0].replace("ct_", "").split("_")  # e.g. shaded, 512, sd0.5
    name = f"{kind}\n{size}², {step[2:]} mm"
    values = []
    for c in cells[1:4]:
        try:
            values.append(float(c))
        except ValueError:
            values.append(float("nan"))
    rows.append((name, values))
if not rows:
    sys.exit(f"{sys.argv[1]}: no rows of the peer benchmark's table")

labels = ["VTK GPU mapper (llvmpipe)", "VTK fixed-point CPU mapper", "volray (llvmpipe)"]
colours = ["#9e9e9e", "#5b8bd0", "#e0762c"]
fig, ax = plt.subplots(figsize=(9, 4.2), dpi=110)
width = 0.27
for k in range(3):
    xs = [i + (k - 1) * width for i in range(len(rows))]
    ys = [r[1][k] for r in rows]
    bars = ax.bar(xs, [0 if math.isnan(y) else y for y in ys], width, label=labels[k],
                  color=colours[k])
    for b, y in zip(bars, ys):
        if not math.isnan(y):
            ax.text(b.get_x() + b.get_width() / 2, y * 1.03, f"{y:.0f}", ha="center",
                    va="bottom", fontsize=7)
ax.set_yscale("log")
ax.set_xticks(range(len(rows)))
ax.set_xticklabels([r[0] for r in rows], fontsize=8)
ax.set_ylabel("median ms per frame (log)")
ax.set_title("Head CT, 12-view orbit, VTK's TF and sample distance; one run, 2 cores", fontsize=9)
ax.legend(fontsize=8, frameon=False)
ax.spines[["top", "right"]].set_visible(False)
fig.tight_layout()
fig.savefig(sys.argv[2])
print(f"wrote {sys.argv[2]}")
