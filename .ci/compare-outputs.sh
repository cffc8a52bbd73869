#!/usr/bin/env bash
# Run the same commands with two debristrack binaries and compare every
# output byte for byte (paths of the two output folders normalised).
# usage: compare_outputs.sh OLD_BIN NEW_BIN WORK_DIR   (run from the repo root)
set -u
OLD=$1; NEW=$2; W=$3
rm -rf "$W"; mkdir -p "$W"
run_both() { # name, then args with @OUT@ for the output folder
  local name=$1; shift
  for side in old new; do
    local bin=$OLD; [ $side = new ] && bin=$NEW
    local out="$W/$side/$name"; mkdir -p "$out"
    local args=(); for a in "$@"; do args+=("${a//@OUT@/$out}"); done
    "$bin" "${args[@]}" > "$out/stdout.txt" 2> "$out/stderr.txt"; echo $? > "$out/rc.txt"
  done
}
S=samples
run_both demo demo --out @OUT@/d
cp -r $S/rendered "$W/rendered-old"; rm -rf "$W/rendered-old/process-output"
cp -r $S/rendered "$W/rendered-new"; rm -rf "$W/rendered-new/process-output"
"$OLD" process "$W/rendered-old/experiment.toml" --out "$W/old/process" > /dev/null 2>&1; echo "old process rc $?"
"$NEW" process "$W/rendered-new/experiment.toml" --out "$W/new/process" > /dev/null 2>&1; echo "new process rc $?"
for f in md csv json; do run_both compare-$f compare --experiment $S/thesis/test1.csv --case $S/thesis/test1.toml --format $f; done
run_both compare-ens compare --experiment $S/thesis/test2.csv --case $S/thesis/test2.toml --format md --ensemble 40 --seed 3 --point-estimate
run_both compare-printed compare --experiment $S/thesis/test2.csv --case $S/thesis/test2.toml --format csv --vortex built-in:vortex-vane5
run_both simulate simulate --case $S/thesis/test2.toml
run_both simulate-rk4 simulate --case $S/thesis/test1.toml --integrator rk4 --dt 0.002 --sample-rate 100
run_both simulate-ens simulate --case $S/thesis/test2.toml --ensemble 20 --seed 2
run_both simulate-pred simulate --case $S/thesis/test2.toml --predictive 20
run_both track-hanging track --rig $S/hanging/rig.toml --grid1 $S/hanging/grid1.csv --grid2 $S/hanging/grid2.csv --log1 $S/hanging/log1.csv --log2 $S/hanging/log2.csv --sync1 17 --sync2 42 --stride 5
run_both track-refine track --rig $S/freeflight/rig.toml --grid1 $S/freeflight/grid1.csv --grid2 $S/freeflight/grid2.csv --log1 $S/freeflight/log1.csv --log2 $S/freeflight/log2.csv --sync1 17 --sync2 41.6 --refine-sync --pixel-sigma 0.3
for f in md csv; do run_both hang-$f hang --table $S/thesis/hang-spheres.csv --format $f; done
run_both hang-single hang --object sphere --diameter 25.4mm --mass 0.26g --string-length 889mm --drop 749mm --swirl 0.08 --vmax 2.04
"$NEW" track --rig $S/hanging/rig.toml --grid1 $S/hanging/grid1.csv --grid2 $S/hanging/grid2.csv --log1 $S/hanging/log1.csv --log2 $S/hanging/log2.csv --sync1 17 --sync2 42 --stride 5 -o "$W/hanging-track.csv" 2>/dev/null
for f in md csv; do run_both validate-$f validate-stereo --track "$W/hanging-track.csv" --measured-height 965mm --measured-radius 363mm --format $f; done
for f in md csv; do run_both calibrate-$f calibrate --grid $S/hanging/grid1.csv --grid $S/hanging/grid2.csv --format $f; done
run_both calibrate-rig calibrate --grid $S/hanging/grid1.csv --grid $S/hanging/grid2.csv --rig $S/hanging/rig.toml
run_both report report --batch $S/thesis/tests.toml --out @OUT@/r
run_both report-base report --experiment $S/thesis/test1.csv --case $S/thesis/test1.toml --baseline-vortex built-in:vortex-vane5 --ensemble 30 --out @OUT@/r
run_both fit fit --batch $S/thesis/tests.toml --starts 4 --write-vortex @OUT@/v.toml
run_both detect-grid detect-grid --image $S/rendered/grid1.png --anchor 484,269=1.270,0.508 -o @OUT@/g.csv
run_both detect-object detect-object --frames $S/rendered/frames1 --exclude 4,4,20,20 -o @OUT@/l.csv
run_both detect-sync detect-sync --frames $S/rendered/frames1 --roi 8,8,12,12
run_both export export dltdv8 "$W/hanging-track.csv" --out @OUT@/x
run_both synth synth --out @OUT@/s --seed 5
run_both scale scale --help
echo "== differences (paths normalised):"
cd "$W"
for d in old/*; do
  n=${d#old/}
  diff -r <(cd old/$n && find . -type f | sort) <(cd new/$n && find . -type f | sort) > /dev/null || echo "$n: file lists differ"
  for f in $(cd old/$n && find . -type f | sort); do
    if [ -f "new/$n/$f" ]; then
      if ! cmp -s <(sed "s#$W/old#OUT#g; s#rendered-old#rendered#g" "old/$n/$f") <(sed "s#$W/new#OUT#g; s#rendered-new#rendered#g" "new/$n/$f"); then
        echo "$n/$f differs"
      fi
    fi
  done
done
