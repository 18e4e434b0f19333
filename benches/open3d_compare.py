#!/usr/bin/env python3
"""Side by side with Open3D: the same files, the same run, ratios first.

For each cloud file, times Open3D's `voxel_down_sample(0.05)` + `estimate_normals(KNN 30)`
(reading excluded, and its reading on its own) and `scanwalk model FILE --json` (every
stage it reports except a separate `read`: scanwalk reads while it voxelizes, so its
`bounds` and `voxel` stages include reading the file twice), alternating the two
`--repeat` times, and prints the medians and two ratios (Open3D time / scanwalk time:
above 1 means scanwalk is faster): Open3D without its reading against scanwalk with its
own (`ratio`, the conservative one), and both with reading (`ratio_with_read`), with the
machine's load before and after.

    python3 benches/open3d_compare.py [--scanwalk target/release/scanwalk] [--repeat 3]
        [--json] FILE...

Without Open3D (`pip install open3d-cpu`; on Debian also `apt-get install libusb-1.0-0`)
it prints `SKIP ...` and exits 0. Used by `benches/open3d_compare.sh`, which makes the
clouds and builds scanwalk first.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import time

# The comparison (issue 13): Open3D's usual downsampling voxel for indoor scans,
# the same as scanwalk's default `--voxel`, and its usual normal neighbourhood.
VOXEL_M = 0.05
KNN = 30


def load_average():
    """The 1-minute load average, as `uptime` prints it first."""
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def time_open3d(o3d, path):
    """Seconds of reading and of voxel + normals, and the points before and after."""
    start = time.perf_counter()
    cloud = o3d.io.read_point_cloud(path)
    read = time.perf_counter() - start
    n_in = len(cloud.points)
    if n_in == 0:
        raise RuntimeError(f"{path}: Open3D read no points")
    start = time.perf_counter()
    down = cloud.voxel_down_sample(VOXEL_M)
    mid = time.perf_counter()
    down.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(KNN))
    end = time.perf_counter()
    return {"read": read, "voxel": mid - start, "normals": end - mid, "total": end - start,
            "points": n_in, "q": len(down.points)}


def time_scanwalk(exe, path):
    """Seconds of every `scanwalk model --json` stage but `read`, with the stages."""
    out = subprocess.run([exe, "model", path, "--json"], check=True,
                         capture_output=True, text=True).stdout
    summary = json.loads(out)
    seconds = summary["seconds"]
    stages = {k: v for k, v in seconds.items() if k != "read"}
    return {"stages": stages, "total": sum(stages.values()),
            "points": summary["points_read"], "q": summary["q_points"],
            "peak_rss_bytes": summary.get("peak_rss_bytes")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+")
    parser.add_argument("--scanwalk", default="target/release/scanwalk")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    try:
        import open3d as o3d  # noqa: PLC0415 (optional dependency)
    except ImportError as e:
        print(f"SKIP open3d_compare: Open3D is not installed ({e}); "
              "pip install open3d-cpu (Debian: apt-get install libusb-1.0-0)")
        return 0
    if not os.path.exists(args.scanwalk):
        print(f"open3d_compare: {args.scanwalk} not found (cargo build --release)",
              file=sys.stderr)
        return 2
    if args.repeat < 1:
        print("open3d_compare: --repeat must be at least 1", file=sys.stderr)
        return 2
    report = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="minutes"),
              "open3d": o3d.__version__, "cpus": os.cpu_count(),
              "load_before": load_average(), "clouds": []}
    for path in args.files:
        if not os.path.exists(path):
            print(f"open3d_compare: {path} not found", file=sys.stderr)
            return 2
        o3d_runs, sw_runs = [], []
        for _ in range(args.repeat):
            o3d_runs.append(time_open3d(o3d, path))
            sw_runs.append(time_scanwalk(args.scanwalk, path))
        o3d_med = statistics.median(r["total"] for r in o3d_runs)
        o3d_read = statistics.median(r["read"] for r in o3d_runs)
        sw_med = statistics.median(r["total"] for r in sw_runs)
        stages = {k: statistics.median(r["stages"][k] for r in sw_runs)
                  for k in sw_runs[0]["stages"]}
        report["clouds"].append({
            "file": path, "points": sw_runs[0]["points"], "q": sw_runs[0]["q"],
            "open3d_q": o3d_runs[0]["q"], "ratio": o3d_med / sw_med,
            "ratio_with_read": (o3d_med + o3d_read) / sw_med,
            "open3d_s": o3d_med, "open3d_read_s": o3d_read,
            "open3d_voxel_s": statistics.median(r["voxel"] for r in o3d_runs),
            "open3d_normals_s": statistics.median(r["normals"] for r in o3d_runs),
            "scanwalk_s": sw_med, "scanwalk_stages_s": stages,
            "scanwalk_ns_per_q": sw_med / sw_runs[0]["q"] * 1e9,
            "peak_rss_bytes": sw_runs[0]["peak_rss_bytes"],
        })
    report["load_after"] = load_average()
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"{report['date']}  Open3D {report['open3d']}  {report['cpus']} cpus  "
          f"load {report['load_before']:.2f} -> {report['load_after']:.2f}  "
          f"medians of {args.repeat}")
    for c in report["clouds"]:
        print(f"{c['file']}: ratio {c['ratio']:.2f}x, with reading {c['ratio_with_read']:.2f}x  "
              f"(Open3D voxel+normals {c['open3d_s']:.3f} s "
              f"= {c['open3d_voxel_s']:.3f} + {c['open3d_normals_s']:.3f}, reading "
              f"{c['open3d_read_s']:.3f}; scanwalk model "
              f"{c['scanwalk_s']:.3f} s)  points {c['points']} -> Q {c['q']} "
              f"(Open3D {c['open3d_q']}), scanwalk {c['scanwalk_ns_per_q']:.0f} ns per Q point")
        print("    scanwalk stages: " + ", ".join(
            f"{k} {v:.3f}" for k, v in c["scanwalk_stages_s"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
