#!/usr/bin/env bash
# Renders every panel the binary registers (`furrow screenshot --list`) by itself (--alone) into
# OUTDIR/<panel>.png, and fails when one is blank (pixel standard deviation at or below 0.02 of
# full scale, ImageMagick's identify) or when a panel has no page docs/panels/<panel>.md.
# Panels added by anyone get a screenshot on the next run.
#
# Also the extra views a panel's page shows on another dataset (segmentation-rows.png,
# segmentation-curved-rows.png).
#
# The pictures show a docs workspace made here from the CLI (opencv-doc's chessboards, and
# `furrow synth` mono, aisle, maize-row and VLP-16 sets), not the built-in demo: the demo simulates its data
# in a background job that a single screenshot may not wait out, so its pictures would change with
# the machine's load.
# Usage: docs/render-screenshots.sh [FURROW_BINARY [OUTDIR]]
#        (defaults: build/release/app/furrow, docs/panels/images; pass a temp OUTDIR to only check)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-build/release/app/furrow}")
out=${2:-docs/panels/images}
[ -x "$bin" ] || { echo "render-screenshots: no furrow binary at $bin (build it first)" >&2; exit 1; }
identify=/usr/bin/identify   # ImageMagick's own (a stand-in convert may come first in PATH)
[ -x "$identify" ] || { echo "render-screenshots: ImageMagick is missing (apt-get install imagemagick)" >&2; exit 1; }
opencv=/usr/share/doc/opencv-doc/examples/data
[ -f "$opencv/left01.jpg" ] || { echo "render-screenshots: opencv-doc is missing (apt-get install opencv-doc)" >&2; exit 1; }
min_sd=0.02
mkdir -p "$out"
start=$SECONDS

# A fixed folder, so the path the Workspace panel shows is the same on every run.
ws=${FURROW_DOCS_WORKSPACE:-/tmp/furrow-docs}
rm -rf "$ws"
mkdir -p "$ws"
"$bin" synth mono --out "$ws/sim-mono" --seed 7 --views 12 --motion-blur-views 1 --partly-outside-views 1 \
  --no-board-views 1 >/dev/null
"$bin" synth aisle --out "$ws/sim-aisle" --seed 9 --views 6 >/dev/null
"$bin" synth lidar --out "$ws/sim-lidar" --seed 10 --views 3 >/dev/null
"$bin" synth rows --out "$ws/sim-maize" --seed 7 --views 8 --width 480 --height 270 >/dev/null
"$bin" synth rows --out "$ws/sim-curved-maize" --seed 5 --views 8 --width 480 --height 270 --curvature-per-m 0.03 >/dev/null
python3 - "$ws" "$opencv" <<'PY'
import json, os, sys
ws, cv = sys.argv[1], sys.argv[2]
def listed(folder, prefix, ext):
    return sorted(os.path.join(folder, f) for f in os.listdir(os.path.join(ws, folder))
                  if f.startswith(prefix) and f.endswith(ext))
lefts = [f"{cv}/left{i:02d}.jpg" for i in range(1, 15) if os.path.exists(f"{cv}/left{i:02d}.jpg")]
rights = [l.replace("/left", "/right") for l in lefts]
board = {"board": "9x6", "square_size_m": 0.025}
manifest = {
    "format": "furrow-workspace", "format_version": 1, "title": "Docs workspace",
    "datasets": [
        {"name": "opencv left camera", "kind": "image_set", "files": lefts, "meta": board},
        {"name": "opencv stereo pairs", "kind": "stereo_pairs", "files": lefts, "right_files": rights, "meta": board},
        {"name": "simulated 720p camera", "kind": "image_set", "files": listed("sim-mono", "view_", ".png"),
         "meta": {**board, "truth": "sim-mono/truth.yaml"}},
        {"name": "simulated poultry aisle", "kind": "image_set", "files": listed("sim-aisle/images", "", ".png"),
         "meta": {"masks": "sim-aisle/masks", "truth": "sim-aisle/truth.yaml", "factor": "4B-3R-2G"}},
        {"name": "simulated maize rows", "kind": "image_set", "files": listed("sim-maize/images", "", ".png"),
         "meta": {"masks": "sim-maize/masks", "truth": "sim-maize/truth.yaml", "factor": "2G-R-B"}},
        {"name": "simulated curved maize rows", "kind": "image_set", "files": listed("sim-curved-maize/images", "", ".png"),
         "meta": {"masks": "sim-curved-maize/masks", "truth": "sim-curved-maize/truth.yaml", "factor": "2G-R-B"}},
        {"name": "simulated VLP-16 scans", "kind": "cloud_frames", "files": listed("sim-lidar", "cloud_", ".pcd"),
         "meta": {"truth": "sim-lidar/truth.yaml"}},
        {"name": "simulated camera + VLP-16", "kind": "image_set", "files": listed("sim-lidar", "image_", ".png"),
         "meta": {"clouds": "sim-lidar", "truth": "sim-lidar/truth.yaml", "board": "8x5", "square_size_m": 0.1}},
    ],
    "results": [],
}
with open(os.path.join(ws, "workspace.json"), "w") as f:
    json.dump(manifest, f, indent=2)
PY
echo "render-screenshots: docs workspace in $ws ($((SECONDS - start)) s)"

# A fresh user each run, so no earlier layout leaks into the pictures.
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
export HOME=$home XDG_CONFIG_HOME=$home/.config XDG_DATA_HOME=$home/.local/share

slug() { tr '[:upper:] ' '[:lower:]-' <<< "$1"; }

failed=0
count=0
# shoot PANEL PNG [DATASET]: the panel alone, on its first dataset or the one named.
shoot() {
  local extra=()
  [ -z "${3:-}" ] || extra=(--dataset "$3")
  if ! "$bin" screenshot --panel "$1" --alone --workspace "$ws" --size 1100x720 ${extra[@]+"${extra[@]}"} --out "$2" >/dev/null; then
    echo "render-screenshots: FAIL: furrow screenshot --panel '$1' --alone ${3:+--dataset '$3'}" >&2; failed=1; return
  fi
  sd=$("$identify" -format '%[fx:standard_deviation]' "$2")
  if awk -v s="$sd" -v m="$min_sd" 'BEGIN { exit !(s <= m) }'; then
    echo "render-screenshots: FAIL: $2 is blank (standard deviation $sd <= $min_sd)" >&2; failed=1
  else
    echo "render-screenshots: $2 (standard deviation $sd, $((SECONDS - start)) s)"
  fi
}
while IFS= read -r panel; do
  [ -n "$panel" ] || continue
  name=$(slug "$panel")
  count=$((count + 1))
  shoot "$panel" "$out/$name.png"
  if [ ! -f "docs/panels/$name.md" ]; then
    echo "render-screenshots: FAIL: panel '$panel' has no page docs/panels/$name.md" >&2; failed=1
  fi
done < <("$bin" screenshot --list)
# Views a panel's page shows besides its first dataset.
shoot Segmentation "$out/segmentation-rows.png" "simulated maize rows"
shoot Segmentation "$out/segmentation-curved-rows.png" "simulated curved maize rows"

[ "$count" -gt 0 ] || { echo "render-screenshots: FAIL: furrow screenshot --list printed no panel" >&2; exit 1; }
[ "$failed" -eq 0 ] || exit 1
echo "render-screenshots: $count panels rendered, none blank, in $((SECONDS - start)) s"
