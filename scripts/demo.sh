#!/usr/bin/env bash
# The main job on the bundled data: installs what is missing, builds, and reads the
# bundled real scans with adit-map info.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh build
data=../shared/data/real
[ -d "$data" ] || data=tests/data/real
echo
echo "== adit-map info on the bundled real scans =="
build/map_tools/adit-map info "$data"/pcl_room/room_scan1.pcd "$data"/small_gicp/source.ply \
  "$data"/pcl_terrain/samp11-utm.pcd "$data"/locus_garage/query_82_garage.pcd
