#!/usr/bin/env python3
"""`scanwalk evaluate` end to end, two builds side by side in the same run.

Runs each case with a baseline binary and a candidate binary alternately (so both see the
same load), `--repeat` times, and prints each case's median wall time and the ratio
candidate / baseline first. The machine is shared: absolute times move 2-3x between days,
the ratio of alternating runs does not.

    python3 benches/evaluate_compare.py --baseline /tmp/scanwalk_old \
        --candidate target/release/scanwalk --repeat 5

Cases: the README's main job (synthetic office, 3 M points, four profiles, report with its
pictures), whole-building mode (every place to the entrance, four profiles, no scene), and
the bundled real scan (four profiles). Exits 1 if a run fails.
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

REAL = "data/scans/indoor_room_lidar.pcd"
CASES = {
    "main job (office 3 M, 4 profiles)": ["evaluate"],
    "whole building (108 evaluations, no scene)": ["evaluate", "--building", "--no-scene"],
    "real scan (4 profiles)": [
        "evaluate",
        REAL,
        "--from=-1.0,1.5,-1.27",
        "--to=6.0,0.5,-1.27",
        "--profile",
        "all",
    ],
}


def run(binary, args, report):
    t = time.perf_counter()
    r = subprocess.run(
        [binary, *args, "--report", report],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"{binary} {' '.join(args)} failed ({r.returncode}): {r.stderr[-2000:]}")
    return dt


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--baseline", required=True)
    p.add_argument("--candidate", default="target/release/scanwalk")
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    load0 = os.getloadavg()[0]
    start = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in CASES.items():
            times = {"baseline": [], "candidate": []}
            for k in range(a.repeat):
                # Alternate which goes first, so neither always runs on a warm cache.
                order = ["baseline", "candidate"] if k % 2 == 0 else ["candidate", "baseline"]
                for who in order:
                    binary = a.baseline if who == "baseline" else a.candidate
                    times[who].append(run(binary, args, os.path.join(tmp, who)))
            b, c = (statistics.median(times[w]) for w in ("baseline", "candidate"))
            rows.append((name, c / b, b, c, times))
    load1 = os.getloadavg()[0]
    print(f"{start}, load {load0:.2f} -> {load1:.2f}, {a.repeat} alternating runs each")
    print("| case | candidate / baseline | baseline median | candidate median | runs (b; c) |")
    print("| --- | --- | --- | --- | --- |")
    for name, ratio, b, c, t in rows:
        runs = "; ".join(
            ", ".join(f"{x:.2f}" for x in t[w]) for w in ("baseline", "candidate")
        )
        print(f"| {name} | **{ratio:.2f}x** | {b:.2f} s | {c:.2f} s | {runs} |")


if __name__ == "__main__":
    main()
