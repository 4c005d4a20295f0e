#!/usr/bin/env bash
# Regenerates the settings tables of docs/configuration.md (everything below its marker line)
# from the Localizer's settings table, through `adit-server --help-localizer`.
# Usage: scripts/gen-config-doc.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
server=${1:-build}/server/adit-server
doc=docs/configuration.md
marker='<!-- Generated below by scripts/gen-config-doc.sh from src/localize/settings_table.cpp. -->'
if [ ! -x "$server" ]; then
  echo "gen-config-doc: $server not found; build first (scripts/build.sh build)" >&2
  exit 1
fi
if ! grep -qxF "$marker" "$doc"; then
  echo "gen-config-doc: $doc lacks the marker line: $marker" >&2
  exit 1
fi
tmp=$(mktemp)
sed "/^$(printf '%s' "$marker" | sed 's/[][\.*^$/]/\\&/g')\$/q" "$doc" >"$tmp"
{ echo; "$server" --help-localizer; } >>"$tmp"
mv "$tmp" "$doc"
echo "gen-config-doc: wrote $doc"
