#!/usr/bin/env bash
# The paper's experiments in the simulator (docs/accuracy.md): renders each survey once, turns it
# into a cloud with each sheet model (and, for the pipes, each pose source), and measures it.
#   bash scripts/accuracy-survey.sh [OUT_DIR]     (default build/accuracy; about 10 minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/accuracy}
bin=build/host-release/host-tools
mkdir -p "$out"
render() {  # name, slv-sim arguments...
  local name=$1; shift
  [ -f "$out/$name.slvrec" ] || "$bin/simulator/slv-sim" "$@" -o "$out/$name" > "$out/$name.sim.log" 2>&1
}
render plate --preset square-plate --working-distance 0.7 --speed 0.02
render starfish --preset starfish --speed 0.02
render straight --preset straight-pipe
render curved --preset curved-pipe
render spatial --preset spatial-pipe
# slv-evaluate exits 3 when a measure could not be computed (it says which): part of the table
# ("no fit"), not a reason to stop.
evaluate() { "$bin/evaluation/slv-evaluate" "$@" || [ "$?" -eq 3 ]; }
for name in plate starfish straight curved spatial; do
  for model in table exact planar; do
    "$bin/cloud/slv-cloud" -q "$out/$name.slvrec" -m "$model" -p truth -o "$out/${name}_$model.ply" > /dev/null
    echo "== $name, $model model, true poses"
    evaluate "$out/${name}_$model.ply" -r "$out/$name.slvrec" --json "$out/${name}_$model.json" | tail -n +2
  done
done
for name in straight curved spatial; do
  for pose in dr fused; do
    "$bin/cloud/slv-cloud" -q "$out/$name.slvrec" -m table -p "$pose" -o "$out/${name}_$pose.ply" > /dev/null
    echo "== $name, table model, $pose poses (tied to the first frame's true pose)"
    evaluate "$out/${name}_$pose.ply" -r "$out/$name.slvrec" --json "$out/${name}_$pose.json" | tail -n +2
  done
done
