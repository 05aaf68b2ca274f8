#!/usr/bin/env bash
# Hashes what lanes produces, so a refactor can show it changed nothing: renders of the
# bundled Cornell box under every integrator family at 1 and 2 threads (and AOVs), the
# default scene, the dragon yardstick, and the hits of every kernel and BVH width on primary,
# shadow and diffuse rays of the Stanford bunny, plus `lanes trace --stats` counts.
#
#   tools/behaviour_hashes.sh BUILD_DIR OUT_DIR > hashes.txt      (before and after; diff them)
#
# The dragon and bunny come from ../shared/scenes (or LANES_SHARED_DIR); without them those
# lines are missing from both runs alike.
set -u
build=$(cd "$1" && pwd); out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
shared=${LANES_SHARED_DIR:-$root/../shared}
lanes=$build/lanes
mkdir -p "$out" && rm -f "$out"/*
cp "$root"/scenes/cornell/*.obj "$out"/
photon='photonmapper"><integer name="photonCount" value="200000"/></integrator><x y="'
for integrator in path_mis direct_mis direct_ems direct_mats whitted path_mats path_ems ao "$photon"; do
  name=${integrator%%\"*}
  sed "s|<integrator type=\"path_mis\"/>|<integrator type=\"$integrator\"/>|; s|<x y=\"\"/>||" \
    "$root"/scenes/cornell/cornell.xml > "$out/c_$name.xml"
done
for scene in "$out"/c_*.xml; do
  for threads in 1 2; do
    "$lanes" render "$scene" -o "${scene%.xml}_t$threads.exr" --spp 4 --threads $threads --quiet >/dev/null 2>&1 ||
      echo "FAIL $scene"
  done
done
"$lanes" render "$out/c_path_mis.xml" -o "$out/aov.exr" --spp 4 --aov albedo,normal,depth --quiet >/dev/null 2>&1 || echo "FAIL aov"
"$lanes" render "$root/scenes/default/default.xml" -o "$out/default.exr" --quiet >/dev/null 2>&1 || echo "FAIL default"
if [ -f "$shared/scenes/dragon/dragon-normals.xml" ]; then
  "$lanes" render "$shared/scenes/dragon/dragon-normals.xml" -o "$out/dragon.exr" --threads 2 --quiet >/dev/null 2>&1 ||
    echo "FAIL dragon"
fi
mesh=$shared/scenes/bunny/stanford-bunny.obj
if [ -f "$mesh" ]; then
  for kind in primary shadow diffuse; do
    "$lanes" rays "$mesh" --kind $kind --width 256 --height 256 -o "$out/$kind.rays" >/dev/null 2>&1
    for kernel in single packet4 packet8 packet16 hybrid auto; do
      for width in 4 8 16; do
        "$lanes" trace "$mesh" "$out/$kind.rays" --kernel $kernel --bvh-width $width --min-time 0 \
          -o "$out/h_${kind}_${kernel}_$width.hits" >/dev/null 2>&1 || echo "FAIL trace $kind $kernel $width"
      done
    done
    "$lanes" trace "$mesh" "$out/$kind.rays" --bvh-width 2 --min-time 0 -o "$out/h_${kind}_bvh2.hits" >/dev/null 2>&1 ||
      echo "FAIL trace $kind bvh2"
    "$lanes" trace "$mesh" "$out/$kind.rays" --kernel single --bvh-width 16 --min-time 0 --stats --json 2>/dev/null |
      /usr/bin/python3 -c "import json,sys; d=json.load(sys.stdin); print('stats $kind', d['nodes_per_ray'], d['leaves_per_ray'], d['triangles_per_ray'])"
  done
fi
cd "$out" && rm -f ./*.obj && sha256sum ./*.exr ./*.png ./*.hits ./*.rays | sort -k2
