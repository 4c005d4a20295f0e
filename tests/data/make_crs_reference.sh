#!/usr/bin/env bash
# Regenerates tests/data/crs_reference.csv with PROJ (Debian proj-bin: cs2cs, proj).
# Run once; the CSV is committed and test_geo checks adit::geo::Crs against it to 1 mm.
#
# Columns: crs (Adit spelling), lat, lon (deg), h (m, ellipsoidal), E, N, H (m, from
# cs2cs between the EPSG geographic base and the EPSG grid, so the EPSG definitions are
# checked, not just the maths), convergence_deg and point_scale (from `proj -V` on the
# grid's PROJ string).
set -euo pipefail
out="$(dirname "$0")/crs_reference.csv"
command -v cs2cs >/dev/null || { echo "needs cs2cs (apt-get install proj-bin)" >&2; exit 1; }

# crs  source(geographic, lat-lon order)  target  axis-order(en|ne)  proj-string  points "lat lon h;..."
rows=(
  "EPSG:5186|EPSG:4737|EPSG:5186|ne|38 127 0;37.5 127.5 100;36.2 126.1 -350.5;38.9 128.6 1200;35.0 125.5 20"
  "EPSG:5185|EPSG:4737|EPSG:5185|ne|38 125 0;37.1 124.4 50;34.5 126.2 10"
  "EPSG:5187|EPSG:4737|EPSG:5187|ne|37.3 129.2 -800;36.0 128.3 300;38.4 130.1 5"
  "EPSG:5188|EPSG:4737|EPSG:5188|ne|37.5 130.9 0;37.2 131.8 20"
  "EPSG:5181|EPSG:4737|EPSG:5181|ne|37.5 127.5 100;36.2 126.1 -350.5"
  "EPSG:32652|EPSG:4326|EPSG:32652|en|37.5 129.0 0;35.1 126.2 -500;40.0 131.9 900;0.5 127.0 0"
  "utm:52N|EPSG:4326|EPSG:32652|en|36.7 128.4 -250"
  "EPSG:32759|EPSG:4326|EPSG:32759|en|-41.3 171.2 0;-45.9 168.3 -1000;-0.5 174.0 10"
  "utm:33S|EPSG:4326|EPSG:32733|en|-22.6 15.1 -420;-30.0 12.5 0"
  "EPSG:2193|EPSG:4167|EPSG:2193|ne|-41.3 174.8 0;-45.9 170.5 -650;-36.8 174.7 30;-44.0 168.0 500"
  "EPSG:27700|EPSG:4277|EPSG:27700|en|51.5 -0.12 0;55.9 -3.2 100;50.1 -5.5 -900;57.5 -6.9 0"
  "tm:lat0=-23.5,lon0=119.75,k=0.99995,x0=50000,y0=3000000,ellps=WGS84|+proj=longlat +ellps=WGS84 +no_defs|+proj=tmerc +lat_0=-23.5 +lon_0=119.75 +k=0.99995 +x_0=50000 +y_0=3000000 +ellps=WGS84 +units=m +no_defs|en|-23.4 119.8 -300;-22.9 118.9 400;-24.6 121.2 0"
  "tm:lat0=46,lon0=-81,k=0.9999,x0=300000,y0=0,ellps=GRS80|+proj=longlat +ellps=GRS80 +no_defs|+proj=tmerc +lat_0=46 +lon_0=-81 +k=0.9999 +x_0=300000 +y_0=0 +ellps=GRS80 +units=m +no_defs|en|46.5 -81.0 -1500;47.4 -79.3 250"
)

echo "crs,lat,lon,h,E,N,H,convergence_deg,point_scale" > "$out"
for row in "${rows[@]}"; do
  IFS='|' read -r crs src dst order points <<<"$row"
  if [[ "$dst" == EPSG:* ]]; then
    projstr=$(projinfo "$dst" -o PROJ -q | tail -1 | sed 's/ +type=crs//')
  else
    projstr="$dst"
  fi
  IFS=';' read -ra pts <<<"$points"
  for p in "${pts[@]}"; do
    read -r lat lon h <<<"$p"
    if [[ "$src" == EPSG:* ]]; then in="$lat $lon $h"; else in="$lon $lat $h"; fi
    if [[ "$src" == EPSG:* ]]; then
      read -r a b z < <(echo "$in" | cs2cs -f %.6f "$src" "$dst")
    else
      read -r a b z < <(echo "$in" | cs2cs -f %.6f $src +to $dst)
    fi
    if [[ "$order" == ne ]]; then e=$b; n=$a; else e=$a; n=$b; fi
    v=$(echo "$lon $lat" | proj -V $projstr)
    conv=$(echo "$v" | sed -n 's/^Convergence.*\[ *\([-0-9.e]*\) *\].*/\1/p')
    scale=$(echo "$v" | sed -n 's/^Parallel scale (k) : *\([0-9.]*\).*/\1/p')
    echo "\"$crs\",$lat,$lon,$h,$e,$n,$z,$conv,$scale" >> "$out"
  done
done
echo "wrote $(($(wc -l < "$out") - 1)) reference points to $out"
