#!/usr/bin/env bash
# Open3D's voxel + normals against `scanwalk model`, same files, same run (issue 13):
# the 7 M-point synthetic office, the same as 5 cm voxel centres, and the bundled real
# scan. Makes the clouds once under target/bench-clouds (about 130 MB) and keeps them.
#
#   bash benches/open3d_compare.sh [--repeat N] [--json]
#
# Prints `SKIP ...` and exits 0 where Open3D is not installed
# (pip install open3d-cpu; Debian: apt-get install libusb-1.0-0).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! python3 -c 'import open3d' 2>/dev/null; then
    echo "SKIP open3d_compare: Open3D is not installed (pip install open3d-cpu; Debian: apt-get install libusb-1.0-0)"
    exit 0
fi
target="${CARGO_TARGET_DIR:-target}"
cargo build --release --quiet
exe="$target/release/scanwalk"
dir="$target/bench-clouds"
mkdir -p "$dir"
# The issue's size: 7 M points, seed 1.
points="${SCANWALK_BENCH_POINTS:-7000000}"
raw="$dir/office_${points}.ply"
centres="$dir/office_${points}_voxel_centres_0.05.ply"
[ -f "$raw" ] || "$exe" synth office --points "$points" --seed 1 --out "$raw"
[ -f "$centres" ] || "$exe" synth office --points "$points" --seed 1 --voxel-centres 0.05 --out "$centres"
uptime
python3 benches/open3d_compare.py --scanwalk "$exe" "$@" "$raw" "$centres" data/scans/indoor_room_lidar.pcd
uptime
