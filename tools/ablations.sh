#!/bin/sh
# The ablation table's rows and the baselines for one seed, trained and evaluated into
# RUNS/<row>/seed<SEED>/, then collected into RUNS/tables/ablations.md.
#
#   tools/ablations.sh DATA RUNS SEED
#
# DATA is a `hearth gen` dataset (train, valid_seen, valid_unseen) with `hearth perception
# features` cached. Every command resumes where a killed run stopped, and rows copy the
# policies they share with earlier rows (--reuse) instead of training them again; rerun the
# script with the same arguments to continue. HEARTH names the binary (default: hearth).
set -eu
H=${HEARTH:-hearth}
# MASKS names the evaluations' mask model (default: the shipped one); the README's tables used
# MASKS=assets/models/masks-144.
M=${MASKS:+--masks $MASKS}
DATA=$1
RUNS=$2
SEED=$3
R="--data $DATA --epochs 8 --decay-epochs 6 --seed $SEED"
# Closed-loop scores during training for the two rows of the learning-efficiency figure only.
CURVE="--eval-every 2"
NONE="--eval-every 0"
row() { echo "$RUNS/$1/seed$SEED"; }

$H train mcr $R $CURVE --out "$(row full)"
$H train mcr $R $NONE --ablation wo-oem --out "$(row wo-oem)" --reuse "$(row full)"
$H train mcr $R $NONE --ablation wo-mip --out "$(row wo-mip)" --reuse "$(row full)"
$H train mcr $R $CURVE --ablation wo-nih --out "$(row wo-nih)" --reuse "$(row full)"
$H train mcr $R $NONE --ablation oem-only --out "$(row oem-only)" --reuse "$(row wo-nih)"
$H train mcr $R $NONE --ablation nih-only --out "$(row nih-only)" --reuse "$(row wo-oem)" --reuse "$(row wo-mip)"
$H train seq2seq $R $NONE --out "$(row seq2seq)"
$H train moca $R $NONE --out "$(row moca)"

for split in valid_seen valid_unseen; do
  E="--data $DATA --split $split --no-subgoals"
  for r in full wo-oem wo-nih wo-mip oem-only nih-only; do
    $H eval --agent mcr $M --mcr "$(row $r)" $E --out "$(row $r)/$split.json"
  done
  for b in seq2seq moca; do
    $H eval --agent $b $M --mcr "$(row $b)" $E --out "$(row $b)/$split.json"
  done
  # The rows that only change how the full agent runs.
  mkdir -p "$(row wo-lem)" "$(row oracle)"
  $H eval --agent mcr $M --mcr "$(row full)" $E --no-loop-escape --out "$(row wo-lem)/$split.json"
  $H eval --agent mcr $M --mcr "$(row full)" $E --perception oracle --out "$(row oracle)/$split.json"
done

$H report ablations --runs "$RUNS" --out "$RUNS/tables"
$H report curves --run "MCR-Agent=$(row full)" --run "flat (w/o NIH)=$(row wo-nih)" \
  --out "$RUNS/tables/learning_efficiency_seed$SEED.png"
