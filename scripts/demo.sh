#!/usr/bin/env bash
# The main job on the bundled demo mine: install what is missing, build, pack the demo
# map (once per map and adit-map build), start adit-server on it, localize a demo scan with the adit client, print
# the pose in grid coordinates and its error against the simulator's ground truth, then
# stop the server. Also reads the bundled real scans with adit-map info.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
b=${ADIT_BUILD_DIR:-build}
# Only what the demo runs; the test command builds the rest.
ADIT_TARGETS="adit-map adit-server adit-client" scripts/build.sh "$b"

demo=maps/demo
map=$b/maps/demo.adm
section=${ADIT_DEMO_SECTION:-vlp16_20m_03}
crs=$(python3 -c "import json;print('EPSG:%d' % json.load(open('$demo/manifest.json'))['crs']['epsg'])")

# Packed once; again when the demo map or adit-map (the package format) is newer.
if [ ! -f "$map" ] || [ "$demo/map/map_grid.las" -nt "$map" ] || [ "$b/map_tools/adit-map" -nt "$map" ]; then
  echo "== packing the demo map ($demo/map/map_grid.las, $crs) =="
  mkdir -p "$b/maps"
  "$b/map_tools/adit-map" pack "$demo/map/map_grid.las" --trajectory "$demo/map/trajectory_grid.tum" \
    --crs "$crs" -o "$map"
fi

echo
echo "== starting adit-server on the demo map =="
log=$(mktemp)
"$b/server/adit-server" --map demo="$map" --listen 127.0.0.1:0 >"$log" 2>&1 &
server=$!
trap 'kill -TERM $server 2>/dev/null || true; wait $server 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 1 600); do
  grep -q "listening on" "$log" && break
  kill -0 $server 2>/dev/null || { cat "$log"; exit 1; }
  sleep 0.1
done
url=$(grep -o "http://[0-9.]*:[0-9]*" "$log" | head -n1)
echo "adit-server: $url"

echo
echo "== localizing $section =="
cloud=$(python3 -c "import json;m=json.load(open('$demo/manifest.json'));print(next(s['cloud'] for s in m['sections'] if s['id']=='$section'))")
traj=$(python3 -c "import json;m=json.load(open('$demo/manifest.json'));print(next(s['trajectory'] for s in m['sections'] if s['id']=='$section'))")
result=$(mktemp --suffix=.json)
set +e
"$b/client/adit" localize --server "$url" --map demo "$demo/$cloud" --trajectory "$demo/$traj" -o "$result"
rc=$?
set -e
python3 scripts/demo_error.py "$result" "$demo/manifest.json" "$section"
rm -f "$result"

data=../shared/data/real
if [ -d "$data" ]; then
  echo
  echo "== adit-map align: a real outdoor scan pair (small_gicp) against its reference =="
  "$b/map_tools/adit-map" align "$data"/small_gicp/source.ply "$data"/small_gicp/target.ply \
    --normal-radius 1.5 --fpfh-radius 3 --icp-voxel 0.25 --icp-normal-radius 1.5 \
    --reference "$data"/small_gicp/T_target_source.txt
  echo
  echo "== adit-map info on bundled real scans =="
  "$b/map_tools/adit-map" info "$data"/pcl_room/room_scan1.pcd "$data"/small_gicp/source.ply \
    "$data"/pcl_terrain/samp11-utm.pcd
fi
exit $rc
