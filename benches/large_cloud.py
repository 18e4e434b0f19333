#!/usr/bin/env python3
"""A scan larger than memory (issue 13): the 200 M-point synthetic office against the 7 M one.

Makes both clouds once as binary PLY under target/bench-clouds (the 200 M file is 3.2 GB and
takes about two minutes to make; it is kept), then runs `scanwalk model FILE --json` on
each, in one run, and prints:

* the file-to-model wall time of each and their ratio (target: at most 20x);
* the peak resident memory of each (`peak_rss_bytes`; target for 200 M: under 2 GB) and
  bytes per input point;
* whether the two models agree: the same floors (height within 2 cm, area within 5 %), the
  same stairs (riser count, each riser within 1 cm) and the same ramps (slope within 0.5
  degrees, rise within 2 cm).

    python3 benches/large_cloud.py [--scanwalk target/release/scanwalk]
        [--points 200000000] [--base-points 7000000] [--json]

Exits 1 when a target is missed or the models disagree, 2 on bad use.
"""

import argparse
import datetime
import json
import os
import subprocess
import sys
import time

GIB = 1 << 30
# The targets.
MAX_RSS_BYTES = 2 * GIB
MAX_TIME_RATIO = 20.0
# What "the same model" allows between a scan and one 30x as dense.
FLOOR_AREA_M2 = 50.0
FLOOR_DZ_M = 0.02
FLOOR_AREA_REL = 0.05
RISER_TOL_M = 0.01
RAMP_SLOPE_DEG = 0.5
RAMP_RISE_M = 0.02


def make(exe, points, path):
    if not os.path.exists(path):
        os.makedirs(os.path.dirname(path), exist_ok=True)
        subprocess.run([exe, "synth", "office", "--points", str(points), "--seed", "1",
                        "--out", path], check=True)


def model(exe, path):
    start = time.perf_counter()
    out = subprocess.run([exe, "model", path, "--json"], check=True,
                         capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    summary = json.loads(out)
    summary["wall_s"] = wall
    return summary


def floors(m):
    return [r for r in m["regions"] if r["area_m2"] >= FLOOR_AREA_M2]


def disagreements(base, large):
    """What differs between the two models, as sentences (empty when they agree)."""
    out = []
    fb, fl = floors(base), floors(large)
    if len(fb) != len(fl):
        out.append(f"{len(fl)} floors of {FLOOR_AREA_M2} m2 or more, base {len(fb)}")
    for b in fb:
        match = [r for r in fl if abs(r["height_m"] - b["height_m"]) <= FLOOR_DZ_M]
        if not match:
            out.append(f"no floor at {b['height_m']} m")
        elif abs(match[0]["area_m2"] - b["area_m2"]) > FLOOR_AREA_REL * b["area_m2"]:
            out.append(f"floor at {b['height_m']} m: {match[0]['area_m2']} m2, "
                       f"base {b['area_m2']} m2")
    if len(base["stairs"]) != len(large["stairs"]):
        out.append(f"{len(large['stairs'])} stairs, base {len(base['stairs'])}")
    for k, (b, l) in enumerate(zip(base["stairs"], large["stairs"])):
        rb, rl = b["riser_heights_m"], l["riser_heights_m"]
        if len(rb) != len(rl):
            out.append(f"stair {k}: {len(rl)} risers, base {len(rb)}")
        elif any(abs(x - y) > RISER_TOL_M for x, y in zip(rb, rl)):
            out.append(f"stair {k}: risers {rl}, base {rb}")
    if len(base["ramps"]) != len(large["ramps"]):
        out.append(f"{len(large['ramps'])} ramps, base {len(base['ramps'])}")
    for k, (b, l) in enumerate(zip(base["ramps"], large["ramps"])):
        if len(b["runs"]) != len(l["runs"]):
            out.append(f"ramp {k}: {len(l['runs'])} runs, base {len(b['runs'])}")
            continue
        for rb, rl in zip(b["runs"], l["runs"]):
            if abs(rb["slope_deg"] - rl["slope_deg"]) > RAMP_SLOPE_DEG \
                    or abs(rb["rise_m"] - rl["rise_m"]) > RAMP_RISE_M:
                out.append(f"ramp {k}: run of {rl['slope_deg']} deg, {rl['rise_m']} m rise; "
                           f"base {rb['slope_deg']} deg, {rb['rise_m']} m")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scanwalk", default="target/release/scanwalk")
    parser.add_argument("--points", type=int, default=200_000_000)
    parser.add_argument("--base-points", type=int, default=7_000_000)
    parser.add_argument("--dir", default="target/bench-clouds")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    if not os.path.exists(args.scanwalk):
        print(f"large_cloud: {args.scanwalk} not found (cargo build --release)", file=sys.stderr)
        return 2
    paths = {n: os.path.join(args.dir, f"office_{n}.ply") for n in (args.base_points, args.points)}
    for n, p in paths.items():
        make(args.scanwalk, n, p)
    report = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="minutes"),
              "cpus": os.cpu_count(), "load_before": os.getloadavg()[0]}
    base = model(args.scanwalk, paths[args.base_points])
    large = model(args.scanwalk, paths[args.points])
    report["load_after"] = os.getloadavg()[0]
    differ = disagreements(base, large)
    ratio = large["wall_s"] / base["wall_s"]
    rss = large.get("peak_rss_bytes")
    report.update({
        "base": {"file": paths[args.base_points], "points": base["points_read"],
                 "q": base["q_points"], "wall_s": base["wall_s"],
                 "peak_rss_bytes": base.get("peak_rss_bytes"), "seconds": base["seconds"]},
        "large": {"file": paths[args.points], "points": large["points_read"],
                  "q": large["q_points"], "wall_s": large["wall_s"],
                  "peak_rss_bytes": rss, "seconds": large["seconds"]},
        "time_ratio": ratio, "disagreements": differ,
    })
    ok = not differ and ratio <= MAX_TIME_RATIO and rss is not None and rss < MAX_RSS_BYTES
    report["targets_met"] = ok
    if args.json:
        print(json.dumps(report, indent=2))
        return 0 if ok else 1
    print(f"{report['date']}  {report['cpus']} cpus  load {report['load_before']:.2f} -> "
          f"{report['load_after']:.2f}")
    for name in ("base", "large"):
        r = report[name]
        per = r["peak_rss_bytes"] / r["points"] if r["peak_rss_bytes"] else float("nan")
        print(f"{r['file']}: {r['points']} points -> Q {r['q']}, {r['wall_s']:.1f} s file to "
              f"model, peak RSS {r['peak_rss_bytes'] / 1e6:.0f} MB ({per:.1f} bytes a point)")
        print("    stages: " + ", ".join(f"{k} {v:.2f}" for k, v in r["seconds"].items()))
    print(f"time ratio {ratio:.1f}x (target <= {MAX_TIME_RATIO:.0f}x); peak RSS "
          f"{(rss or 0) / GIB:.2f} GiB (target < {MAX_RSS_BYTES / GIB:.0f} GiB)")
    print("models agree" if not differ else "models differ:\n    " + "\n    ".join(differ))
    print("targets met" if ok else "TARGETS MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
