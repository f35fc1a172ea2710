#!/bin/sh
# DAgger on the whole training set against imitation at equal gradient steps, for one seed:
# the imitation agent (all policies) in RUNS/mcr, one DAgger round of 750 rollouts retraining
# the master policy, then the master policy trained by imitation alone for as many batches in
# RUNS/imit (beside a copy of the same interaction policies); every arm on both validation
# splits, results in RUNS/<arm>_<split>.json.
#
#   tools/dagger_full.sh DATA RUNS SEED
#
# DATA is a `hearth gen` dataset with `hearth perception features` cached. Every command
# resumes where a killed run stopped; rerun with the same arguments to continue. HEARTH names
# the binary (default: hearth).
set -eu
H=${HEARTH:-hearth}
# MASKS names the evaluations' mask model (default: the shipped one); the README's tables used
# MASKS=assets/models/masks-144.
M=${MASKS:+--masks $MASKS}
DATA=$1
RUNS=$2
SEED=$3
R="--data $DATA --epochs 8 --decay-epochs 6 --seed $SEED --eval-every 0"
$H train mcr $R --out "$RUNS/mcr" --dagger 1 --dagger-runs 750 --dagger-epochs 8
# Equal gradient steps: 8 epochs of the aggregate's batches, in epochs of the demonstrations'.
epochs=$(python3 -c "
import json, math, sys
seqs = lambda p: json.load(open(p))['sequences']
a, b = seqs('$RUNS/mcr/dagger/round_1/nav/progress.json'), seqs('$RUNS/mcr/nav/progress.json')
print(round(8 * math.ceil(a / 16) / math.ceil(b / 16)))")
mkdir -p "$RUNS/imit"
for m in pickup put heat cool clean slice toggle; do
  [ -d "$RUNS/imit/$m" ] || cp -r "$RUNS/mcr/$m" "$RUNS/imit/$m"
done
$H train mcr --data "$DATA" --epochs "$epochs" --decay-epochs 6 --seed "$SEED" --eval-every 0 \
  --module nav --out "$RUNS/imit"
for split in valid_seen valid_unseen; do
  E="--data $DATA --split $split --no-subgoals"
  $H eval --agent mcr $M --mcr "$RUNS/mcr" $E --out "$RUNS/imitation_${split}.json"
  $H eval --agent mcr $M --mcr "$RUNS/mcr/dagger/round_1" $E --out "$RUNS/dagger_${split}.json"
  $H eval --agent mcr $M --mcr "$RUNS/imit" $E --out "$RUNS/imitation_equal_steps_${split}.json"
done
