#!/usr/bin/env bash
# Regenerates the simulator images of docs/simulator.md from config/scenes.
# usage: docs/images/make-images.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-build}/bin/seam-render
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for s in v_groove butt lap fillet multi_pass flat step; do
  "$bin" --scene config/scenes/$s.yaml --out "$tmp/$s" --frames 1 --annotate 2>/dev/null
  "$bin" --scene config/scenes/${s}_welding.yaml --out "$tmp/${s}_welding" --frames 2 2>/dev/null
  "$bin" montage --out docs/images/sim-$s.png --scale 0.4 --columns 3 \
    "$tmp/$s/frame_000000.png" "$tmp/${s}_welding/frame_000001.png" "$tmp/$s/frame_000000_gt.png"
done
# Eq. (20): the minimum of two consecutive welding frames removes the spatter.
"$bin" montage --out "$tmp/min.png" --scale 1 --minimum "$tmp/v_groove_welding/frame_00000"[01].png
"$bin" montage --out docs/images/sim-min-of-two.png --scale 0.4 --columns 3 \
  "$tmp/v_groove_welding/frame_000000.png" "$tmp/v_groove_welding/frame_000001.png" "$tmp/min.png"
# Scrap in the groove (frame 15 = s 41 mm) and the realistic sensor mode (1536x1024).
"$bin" --scene config/scenes/v_groove_scrap.yaml --out "$tmp/scrap" --frames 16 2>/dev/null
"$bin" --scene config/scenes/v_groove_realistic.yaml --out "$tmp/real" --frames 1 2>/dev/null
"$bin" montage --out docs/images/sim-scrap.png --scale 0.5 "$tmp/scrap/frame_000000.png" "$tmp/scrap/frame_000015.png"
"$bin" montage --out docs/images/sim-realistic.png --scale 0.5 --columns 1 "$tmp/real/frame_000000.png"
# The catalogue's variants (ground truth drawn in) and random scenes of the tuning set.
cat=()
for s in v_groove_root_opening v_groove_shallow v_groove_high_low u_groove bevel bevel_square_left butt_closed \
  butt_backing butt_high_low lap_right lap_rounded lap_sheared fillet_gap fillet_skewed outside_corner; do
  "$bin" --scene config/scenes/$s.yaml --out "$tmp/$s" --frames 1 --annotate 2>/dev/null
  cat+=("$tmp/$s/frame_000000_gt.png")
done
"$bin" montage --out docs/images/sim-catalogue.png --scale 0.3 --columns 5 "${cat[@]}"
"$bin" --random 10 --seed 1 --out "$tmp/random" --annotate --no-centre-line 2>/dev/null
"$bin" montage --out docs/images/sim-random.png --scale 0.25 --columns 5 "$tmp/random/frame_00000"?_gt.png
du -ch docs/images/*.png | tail -1
