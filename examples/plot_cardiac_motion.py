#!/usr/bin/env python3
"""Figures of CardiacMotionAnalysis: the LV volume curve and AHA 17-segment bull's-eyes of end-systolic strain.

Usage: plot_cardiac_motion.py OUTPUT_DIR   (reads summary.json, volumes.csv, strain_aha.csv written there)
Writes OUTPUT_DIR/volume_curve.png and OUTPUT_DIR/strain_bullseye.png.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Wedge  # noqa: E402


def volume_curve(directory, summary):
    times, cavity, imaged = [], [], []
    with open(os.path.join(directory, "volumes.csv")) as f:
        for row in csv.DictReader(f):
            times.append(float(row["time_ms"]))
            cavity.append(float(row["cavity_ml"]))
            imaged.append(float(row.get("imaged_cavity_ml", row["cavity_ml"])))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(times, cavity, "o-", label="cavity closed at the basal rim")
    ax.plot(times, imaged, "s--", label="cavity within the imaged slab", alpha=0.7)
    ed, es = summary["ED_frame"], summary["ES_frame"]
    ax.annotate("ED", (times[ed], cavity[ed]), textcoords="offset points", xytext=(0, 8), ha="center")
    ax.annotate("ES", (times[es], cavity[es]), textcoords="offset points", xytext=(0, -14), ha="center")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("LV volume (mL)")
    ax.set_title("EDV %.0f mL, ESV %.0f mL, EF %.1f %%" % (summary["EDV_ml"], summary["ESV_ml"], summary["EF_percent"]))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "volume_curve.png"), dpi=120)
    plt.close(fig)


def segment_geometry(segment):
    """(inner radius, outer radius, start angle, end angle) of an AHA segment: anterior at the top, septum left."""
    if segment == 17:
        return 0.0, 0.25, 0.0, 360.0
    if segment <= 6:
        ring, k, n, inner, outer = 0, segment - 1, 6, 0.75, 1.0
    elif segment <= 12:
        ring, k, n, inner, outer = 1, segment - 7, 6, 0.5, 0.75
    else:
        ring, k, n, inner, outer = 2, segment - 13, 4, 0.25, 0.5
    width = 360.0 / n
    # Segment 1 (basal anterior) and 13 (apical anterior) are centred at the top (90 degrees) for 6 and 4
    # sectors (the standard layout has 1 at 60-120 degrees), then counter-clockwise: anteroseptal towards the
    # left.
    centre = 90.0 + k * width
    return inner, outer, centre - width / 2, centre + width / 2


def bullseye(directory, summary):
    es = str(summary["ES_frame"])
    values = {"Err": {}, "Ecc": {}, "Ell": {}}
    with open(os.path.join(directory, "strain_aha.csv")) as f:
        for row in csv.DictReader(f):
            if row["frame"] != es or row["segment"] == "global":
                continue
            for key in values:
                values[key][int(row["segment"])] = 100.0 * float(row[key])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.6))
    names = {"Err": "radial", "Ecc": "circumferential", "Ell": "longitudinal"}
    for ax, key in zip(axes, ("Err", "Ecc", "Ell")):
        data = values[key]
        limit = max([abs(v) for v in data.values()] + [1.0])
        norm = matplotlib.colors.Normalize(vmin=-limit, vmax=limit)
        cmap = plt.get_cmap("RdBu_r")
        for segment in range(1, 18):
            inner, outer, a0, a1 = segment_geometry(segment)
            value = data.get(segment)
            colour = cmap(norm(value)) if value is not None else (0.85, 0.85, 0.85, 1.0)
            ax.add_patch(Wedge((0, 0), outer, a0, a1, width=outer - inner, facecolor=colour, edgecolor="black"))
            r = 0.0 if segment == 17 else 0.5 * (inner + outer)
            angle = math.radians(0.5 * (a0 + a1))
            label = "%d\n%s" % (segment, "-" if value is None else "%.1f" % value)
            ax.text(r * math.cos(angle), r * math.sin(angle), label, ha="center", va="center", fontsize=7)
        ax.set_xlim(-1.05, 1.05)
        ax.set_ylim(-1.05, 1.05)
        ax.set_aspect("equal")
        ax.axis("off")
        ax.set_title("%s strain %s at ES (%%)\nglobal %.1f %%" % (
            names[key], key, summary["G%sS_percent" % {"Err": "R", "Ecc": "C", "Ell": "L"}[key]]))
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, fraction=0.046, pad=0.04)
    fig.suptitle("AHA 17 segments, end-systole (frame %s) relative to end-diastole (frame %d); anterior at the top,"
                 " septum on the left" % (es, summary["ED_frame"]), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "strain_bullseye.png"), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 1
    directory = sys.argv[1]
    with open(os.path.join(directory, "summary.json")) as f:
        summary = json.load(f)
    volume_curve(directory, summary)
    bullseye(directory, summary)
    print("figures: %s/{volume_curve.png,strain_bullseye.png}" % directory)
    return 0


if __name__ == "__main__":
    sys.exit(main())
