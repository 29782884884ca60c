#!/usr/bin/env bash
# Regenerates the README's pictures in data/pictures/ from the bundled meshes (data/):
# glTF checkerboards of the one-singularity atlas rendered with f3d (headless, under xvfb), and
# SVG fundamental domains with their neighbouring copies, rasterised with rsvg-convert.
# Needs: a built build/apps/msp, and Debian's f3d, xvfb and librsvg2-bin (not test dependencies).
set -euo pipefail
cd "$(dirname "$0")/.."
msp=build/apps/msp
out=data/pictures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

render() {  # glb png [extra f3d options...]
  local glb=$1 png=$2
  shift 2
  xvfb-run -a f3d --output="$png" --resolution=800,600 "$@" "$glb" > /dev/null 2>&1
}

$msp atlas data/skull_low_resolution.obj -q -o "$tmp/skull.glb" --checker 60
render "$tmp/skull.glb" "$out/atlas-skull-genus2.png"
$msp atlas data/skull_low_resolution.obj -q --picture "$tmp/skull.svg"
rsvg-convert -w 700 "$tmp/skull.svg" -o "$out/domain-skull-genus2.png"
$msp atlas data/eight.off -q -o "$tmp/eight.glb" --picture "$tmp/eight.svg"
render "$tmp/eight.glb" "$out/atlas-eight-genus2.png"
rsvg-convert -w 700 "$tmp/eight.svg" -o "$out/domain-eight-genus2.png"
$msp atlas data/kitten.nf20k.off -q -o "$tmp/kitten.glb" --picture "$tmp/kitten.svg" --checker 30
render "$tmp/kitten.glb" "$out/atlas-kitten-torus.png"
rsvg-convert -w 700 "$tmp/kitten.svg" -o "$out/domain-kitten-torus.png"
$msp hyperbolic data/eight.off -q --scheme circle-packing --picture "$tmp/eight-tiling.svg" --tiles 2
rsvg-convert -w 600 "$tmp/eight-tiling.svg" -o "$out/eight-poincare-tiling.png"
# Fitted Powell–Sabin surfaces (msp fit): deviation from the scan in colour (blue 0 → red at
# --colour-max of the diagonal), and the checkerboard of the chart coordinates.
$msp fit data/skull_low_resolution.obj -q -o "$tmp/skull-fit.glb" --no-control-net --colour-max 0.002
render "$tmp/skull-fit.glb" "$out/fit-skull-genus2.png"
$msp fit data/kitten.nf20k.off -q -o "$tmp/kitten-fit.glb" --no-control-net --checker --colour-max 0.002
render "$tmp/kitten-fit.glb" "$out/fit-kitten-torus.png"
$msp fit data/eight.off -q -o "$tmp/eight-fit.glb" --domain-vertices 300 --colour-max 0.01
render "$tmp/eight-fit.glb" "$out/fit-eight-control-net.png"
# The other schemes: DMS triangular B-splines and the Loop (OpenSubdiv) baseline.
$msp fit data/kitten.nf20k.off -q -o "$tmp/kitten-dms.glb" --scheme dms --control-points 6000 --no-control-net --colour-max 0.002
render "$tmp/kitten-dms.glb" "$out/fit-kitten-dms.png"
$msp fit data/skull_low_resolution.obj -q -o "$tmp/skull-dms.glb" --scheme dms --domain-vertices 600 --grid-fairing --no-control-net --colour-max 0.002
render "$tmp/skull-dms.glb" "$out/fit-skull-dms.png"
$msp fit data/skull_low_resolution.obj -q -o "$tmp/skull-dms-graded.glb" --scheme dms --domain-vertices 600 --no-control-net --colour-max 0.002
render "$tmp/skull-dms-graded.glb" "$out/fit-skull-dms-graded.png"
$msp fit data/skull_low_resolution.obj -q -o "$tmp/skull-loop.glb" --scheme loop --control-points 2000 --colour-max 0.002
render "$tmp/skull-loop.glb" "$out/fit-skull-loop-control-net.png"
echo "pictures written to $out"
