#!/usr/bin/env bash
# Paired runs of the language-encoder training bench: burn (`cargo bench -p agent --bench
# lang_train`) and PyTorch (`tools/pytorch_lang_bench.py --checkpoint`) one right after the other,
# the order alternating, so that a shared machine's load moves both alike. Prints each pair's
# times and PyTorch-time / burn-time (above 1: burn is faster), then the median ratio.
#
#   tools/lang_bench_pairs.sh [PAIRS] [PYTHON] [HIDDEN]
#
# Defaults: 6 pairs, python3, 128 LSTM units per direction (512 is the paper's size).
set -euo pipefail
pairs=${1:-6}
python=${2:-python3}
hidden=${3:-128}
cd "$(dirname "$0")/.."
bench=$(cargo bench -p agent --bench lang_train --no-run --message-format=json 2>/dev/null |
    "$python" -c 'import json,sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "lang_train" and m.get("executable"):
        print(m["executable"])')
burn() { "$bench" --bench "hidden$hidden\$" 2>&1 | awk '/time:/ {print $4 * ($5 == "s" ? 1000 : 1); exit}'; }
torch() { "$python" tools/pytorch_lang_bench.py --checkpoint --hidden "$hidden" | sed -E 's/.*\(([0-9.]+) ms.*/\1/'; }
ratios=()
for ((i = 1; i <= pairs; i++)); do
    if ((i % 2)); then b=$(burn); t=$(torch); else t=$(torch); b=$(burn); fi
    r=$("$python" -c "print(f'{$t / $b:.2f}')")
    ratios+=("$r")
    echo "pair $i: burn $b ms, PyTorch $t ms, PyTorch/burn $r"
done
printf '%s\n' "${ratios[@]}" | "$python" -c 'import statistics,sys
r = [float(x) for x in sys.stdin]
print(f"hidden {sys.argv[1]}: median PyTorch/burn over {len(r)} pairs: {statistics.median(r):.2f} (range {min(r):.2f}-{max(r):.2f})")' "$hidden"
