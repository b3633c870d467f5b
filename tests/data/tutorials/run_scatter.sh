#!/usr/bin/env bash
# Runs a LIGGGHTS tutorial (as installed by the Debian package liggghts 3.8.0)
# once per insertion seed, with LIGGGHTS or granroast, and writes
# <tutorial>/<program>_scatter.csv (one line per seed, see measure.py).
#
# Only the seed of the insert fix is changed; after the last run the lines
#   dump fin all custom 1 final.dump id type radius x y z vx vy vz
#   run 0
# are appended so the final state can be measured (they do not change it).
#
# heatTransfer_2 also dumps f_Temp[0] and measures the temperatures (see measure.py).
# movingMeshGran gets a copy of the tutorial's meshes/ folder and measures the
# kinetic energies at the ends of its bucket runs (steps 30000, 45000, 70000).
#
# usage: tests/data/tutorials/run_scatter.sh liggghts|granroast heatTransfer_1|heatTransfer_2|packing|movingMeshGran [GRANROAST_BINARY]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
prog=$1
name=$2
bin=${3:-$here/../../../target/release/granroast}
tut=/usr/share/doc/liggghts/examples/LIGGGHTS/Tutorials_public/$name
fields="id type radius x y z vx vy vz"
header="seed,inserted,max_z,top_z,mean_z,ke_final,ke_run2"
steps=""  # thermo steps measured as well (measure.py)
case $name in
heatTransfer_1) script=in.heatGran; seed=32452843 ;;
heatTransfer_2) script=in.heatGran; seed=32452843
    fields="$fields f_Temp[0]"
    header="$header,heat_final,mean_T,min_T,max_T" ;;
packing) script=in.packing; seed=32452867 ;;
movingMeshGran) script=in.movingMeshGran; seed=32452843
    steps="30000 45000 70000"
    header="$header,mean_x"
    for t in $steps; do header="$header,ke_$t,erot_$t"; done ;;
*) echo "unknown tutorial $name" >&2; exit 1 ;;
esac
# primes > 10000 that differ from the other seeds of the scripts (LIGGGHTS requires both)
seeds="$seed 49979687 49979693 67867967 67867979"
work=$(mktemp -d)
out=$here/$name/${prog}_scatter.csv
echo "$header" > "$out"
for s in $seeds; do
    d=$work/$s
    mkdir -p "$d/post"
    if [ "$name" = movingMeshGran ]; then cp -r "$tut/meshes" "$d/"; fi
    sed "s/seed $seed /seed $s /" "$tut/$script" > "$d/$script"
    grep -q "seed $s " "$d/$script"
    printf '\ndump fin all custom 1 final.dump %s\nrun 0\n' "$fields" >> "$d/$script"
    case $prog in
    liggghts) (cd "$d" && liggghts -in "$script" -log log.run > /dev/null 2>&1) ;;
    granroast) (cd "$d" && "$bin" -in "$script" -log log.run > /dev/null 2>&1) ;;
    *) echo "unknown program $prog" >&2; exit 1 ;;
    esac
    python3 "$here/measure.py" "$d/log.run" "$d/final.dump" "$s" $steps >> "$out"
done
cat "$out"
rm -rf "$work"
