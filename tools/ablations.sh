#!/bin/sh
# The ablation table's rows and the baselines for one seed, trained and evaluated into
# RUNS/<row>/seed<SEED>/, then collected into RUNS/tables/ablations.md.
#
#   tools/ablations.sh DATA RUNS SEED
#
# DATA is a `hearth gen` dataset (train, valid_seen, valid_unseen) with `hearth perception
# features` cached. Every command resumes where a killed run stopped, and rows copy the
# policies they share with earlier rows (--reuse) instead of training them again; rerun the
# script with the same arguments to continue. Each row is evaluated as soon as it is trained
# (a split whose results exist is not evaluated again), so a run cut short leaves whole rows
# that `hearth report ablations` can already collect. HEARTH names the binary (default: hearth).
# KEEP names a folder (the repository's results/ablations) that each finished row's results,
# and the curve rows' closed-loop scores, are copied into as <row>/seed<SEED>/.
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
# evaluate AGENT ROW MODEL [EVAL FLAGS]: the row's results on both validation splits.
evaluate() {
  agent=$1 name=$2 model=$3
  shift 3
  mkdir -p "$(row "$name")"
  for split in valid_seen valid_unseen; do
    out="$(row "$name")/$split.json"
    [ -f "$out" ] || $H eval --agent "$agent" $M --mcr "$model" --data "$DATA" --split "$split" \
      --no-subgoals "$@" --out "$out"
  done
  keep "$name"
}
# keep ROW: the row's results (and closed-loop scores, if any) into KEEP.
keep() {
  [ -n "${KEEP:-}" ] || return 0
  from=$(row "$1") to="$KEEP/$1/seed$SEED"
  mkdir -p "$to"
  cp "$from/valid_seen.json" "$from/valid_unseen.json" "$to/"
  if [ -d "$from/closed_loop" ]; then
    mkdir -p "$to/closed_loop"
    cp "$from"/closed_loop/*.json "$to/closed_loop/"
  fi
}

$H train mcr $R $CURVE --out "$(row full)"
evaluate mcr full "$(row full)"
# The rows that only change how the full agent runs.
evaluate mcr wo-lem "$(row full)" --no-loop-escape
evaluate mcr oracle "$(row full)" --perception oracle
$H train mcr $R $NONE --ablation wo-mip --out "$(row wo-mip)" --reuse "$(row full)"
evaluate mcr wo-mip "$(row wo-mip)"
$H train mcr $R $NONE --ablation wo-oem --out "$(row wo-oem)" --reuse "$(row full)"
evaluate mcr wo-oem "$(row wo-oem)"
$H train mcr $R $NONE --ablation nih-only --out "$(row nih-only)" --reuse "$(row wo-oem)" --reuse "$(row wo-mip)"
evaluate mcr nih-only "$(row nih-only)"
$H train mcr $R $CURVE --ablation wo-nih --out "$(row wo-nih)" --reuse "$(row full)"
evaluate mcr wo-nih "$(row wo-nih)"
$H train mcr $R $NONE --ablation oem-only --out "$(row oem-only)" --reuse "$(row wo-nih)"
evaluate mcr oem-only "$(row oem-only)"
$H train seq2seq $R $NONE --out "$(row seq2seq)"
evaluate seq2seq seq2seq "$(row seq2seq)"
$H train moca $R $NONE --out "$(row moca)"
evaluate moca moca "$(row moca)"

$H report ablations --runs "$RUNS" --out "$RUNS/tables"
$H report curves --run "MCR-Agent=$(row full)" --run "flat (w/o NIH)=$(row wo-nih)" \
  --out "$RUNS/tables/learning_efficiency_seed$SEED.png"
