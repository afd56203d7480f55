#!/usr/bin/env python3
"""stability_table.py — the table of docs/stability.md, measured.

    python3 tools/stability_table.py [BRISTLE] [OUT_DIR]

Runs every scene of scenes/stress/ through `BRISTLE run` (default ./build/bristle) into
OUT_DIR (default a temporary directory) and prints one Markdown row per case: increments
run, the largest independent balance error, the largest condition estimate, the most
Newton iterations in one solve, the most increment halvings, slip events, H (scene
units) and the energy balance residual. Standard library only.
"""
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile


def fmt(x):
    return "0" if x == 0 else f"{x:.2g}".replace("-", "−") if abs(x) < 1e-3 or abs(x) >= 1e4 \
        else f"{x:.3g}".replace("-", "−")


def sci(x, digits=1):
    return "0" if x == 0 else f"{x:.{digits}e}".replace("-", "−")


def case_row(scene, run_dir, case):
    rows = list(csv.DictReader(open(os.path.join(run_dir, case["name"], "steps.csv"))))
    col = lambda k: [float(r[k]) for r in rows if r[k] not in ("", "nan")]
    cond = [c for c in col("condition") if c > 0]
    return "| {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
        f"{scene} / {case['name']}" if case["name"] != "case" else scene,
        case["steps"], sci(max(col("balance_error"), default=0)),
        sci(max(cond)) if cond else "—", int(max(col("iterations"), default=0)),
        int(max(col("halvings"), default=0)), len(case["slips"]),
        sci(case["hysteresis"], 2) if case["hysteresis"] else "0",
        sci(abs(case["energy_residual"])))


def main():
    bristle = sys.argv[1] if len(sys.argv) > 1 else "./build/bristle"
    out = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="bristle-stability.")
    print("| scene | steps | balance | condition | Newton it. | halvings | slips | H | energy residual |")
    print("|---|---|---|---|---|---|---|---|---|")
    for path in sorted(glob.glob("scenes/stress/*.scene")):
        scene = os.path.basename(path)[:-len(".scene")]
        run_dir = os.path.join(out, scene)
        p = subprocess.run([bristle, "run", path, "-o", run_dir, "--force", "--quiet"],
                           capture_output=True, text=True)
        if p.returncode != 0:
            print(f"| {scene} | failed (exit {p.returncode}): {p.stderr.strip()} |")
            continue
        for case in json.load(open(os.path.join(run_dir, "summary.json")))["cases"]:
            print(case_row(scene, run_dir, case))


if __name__ == "__main__":
    main()
