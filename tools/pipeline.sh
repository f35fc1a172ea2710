#!/bin/sh
# The shipped MCR-Agent from an empty folder, as the README's commands make it: datasets,
# Hearth-language PCC and OEM, cached view features, imitation and one DAgger round, the f16
# copy, and the closed-loop evaluation on both validation splits. Each stage's wall time goes to
# OUT/times.txt, one line per stage, and the total at the end.
#
#   tools/pipeline.sh OUT [SEED]
#
# Every command resumes where a killed run stopped (a finished stage is skipped or only redraws
# its pictures); rerun with the same arguments to continue. A resumed stage's line is the time
# of the run that finished it. `train mcr`'s closed-loop parts (its scores every few epochs and
# the DAgger rollouts) read the instructions with the PCC and OEM these commands train.
# HEARTH names the binary (default: hearth).
set -eu
H=${HEARTH:-hearth}
OUT=$1
SEED=${2:-0}
D="$OUT/data"
mkdir -p "$OUT"
T="$OUT/times.txt"
stage() {
  name=$1
  shift
  start=$(date +%s)
  "$@"
  echo "$name $(($(date +%s) - start)) s" >> "$T"
}
gen() { [ -f "$D/$1.done" ] || { $H gen --split "$1" --episodes "$2" --out "$D" --seed "$SEED" && touch "$D/$1.done"; }; }
echo "pipeline seed $SEED, $(date -u +%FT%TZ)" >> "$T"
begin=$(date +%s)
stage gen_train gen train 2000
stage gen_valid_seen gen valid_seen 60
stage gen_valid_unseen gen valid_unseen 100
stage lang_pcc $H lang train pcc --data "$D" --split train --epochs 3 --out "$OUT/runs/pcc-hearth" --seed "$SEED"
stage lang_oem $H lang train oem --data "$D" --split train --epochs 3 --out "$OUT/runs/oem-hearth" --seed "$SEED"
$H lang compact --model "$OUT/runs/pcc-hearth" --out "$OUT/models/pcc-hearth"
$H lang compact --model "$OUT/runs/oem-hearth" --out "$OUT/models/oem-hearth"
for split in train valid_seen valid_unseen; do
  stage "features_$split" $H perception features --data "$D" --split "$split"
done
stage train_mcr $H train mcr --data "$D" --out "$OUT/runs/mcr" --epochs 8 --decay-epochs 6 --seed "$SEED" \
  --dagger 1 --dagger-runs 750 --dagger-epochs 8 --pcc "$OUT/models/pcc-hearth" --oem "$OUT/models/oem-hearth"
$H train compact --model "$OUT/runs/mcr/dagger/round_1" --out "$OUT/models/mcr"
L="--pcc $OUT/models/pcc-hearth --oem $OUT/models/oem-hearth --mcr $OUT/models/mcr"
for split in valid_seen valid_unseen; do
  stage "eval_$split" $H eval --agent mcr $L --data "$D" --split "$split" --no-subgoals \
    --out "$OUT/mcr_$split.json"
done
echo "total $(($(date +%s) - begin)) s" >> "$T"
