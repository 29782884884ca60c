#!/usr/bin/env bash
# The schemes side by side at equal control-point counts (Powell–Sabin, DMS, Loop): for each mesh, `msp fit
# --scheme S --control-points N` for powell-sabin, dms (degree 3) and loop, and one markdown row
# per mesh and scheme with the errors (relative to the bounding-box diagonal; "output max": the
# output surface's farthest vertex from the scan, which catches overshoots), the continuity
# measure, watertightness and the time. The README's comparison table is this script's output.
#
#   scripts/compare-schemes.sh [-n CONTROL_POINTS] [-b BUILD_DIR] [-s SCHEMES] [-x 'MSP FIT OPTIONS'] MESH...
#
# SCHEMES: comma-separated, default powell-sabin,dms,loop; -x: more options for every fit.
#
# Needs python3 (for reading the JSON reports).
set -euo pipefail
n=3000
build=build
schemes=powell-sabin,dms,loop
extra=""
while getopts "n:b:s:x:" opt; do
  case $opt in
    n) n=$OPTARG ;;
    b) build=$OPTARG ;;
    s) schemes=$OPTARG ;;
    x) extra=$OPTARG ;;
    *) echo "usage: $0 [-n CONTROL_POINTS] [-b BUILD_DIR] [-s SCHEMES] [-x OPTIONS] MESH..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -gt 0 ] || { echo "usage: $0 [-n CONTROL_POINTS] [-b BUILD_DIR] [-s SCHEMES] [-x OPTIONS] MESH..." >&2; exit 2; }
msp="$build/apps/msp"
[ -x "$msp" ] || { echo "$0: $msp not found (build first, or pass -b)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "| mesh | scheme | control points | domain vertices | rms | max | surface rms | output max | rms / PL | normal jump (deg) | C1 jump | watertight | time (s) |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"
for mesh in "$@"; do
  for scheme in ${schemes//,/ }; do
    json="$work/report.json"
    if ! "$msp" fit "$mesh" --scheme "$scheme" --control-points "$n" $extra --repair --quiet --json "$json" >"$work/log" 2>&1; then
      echo "| $(basename "$mesh") | $scheme | failed: $(tail -1 "$work/log" | tr '|' '/') |||||||||||"
      continue
    fi
    python3 - "$json" "$(basename "$mesh")" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
b = j.get("baseline", {})
ratio = f'{j["rms_error"] / b["rms_error"]:.2f}' if b.get("rms_error") else "—"
c1 = "—" if j["c1_max_jump"] is None else f'{j["c1_max_jump"]:.0e}'
print(f'| {sys.argv[2]} | {j["scheme"]} | {j["control_points"]} | {j["domain_vertices"]} | '
      f'{100 * j["rms_error"]:.4f} % | {100 * j["max_error"]:.3f} % | {100 * j["surface_rms_error"]:.4f} % | '
      f'{100 * j["output_max_deviation"]:.2f} % | {ratio} | '
      f'{j["c1_max_normal_jump_deg"]:.0e} | {c1} | {"yes" if j["watertight"] else "no"} | {j["timings_s"]["total"]:.1f} |')
EOF
  done
done
