#!/usr/bin/env bash
# Regenerates docs/TUNING.md's fair tuned comparison: CTC with integral action,
# classical SMC, the hybrid WNN-SMC and super-twisting, each tuned by PSO with
# the same budget on the same 32 robots (scenarios/tune_fair_*.yaml) for three
# optimiser seeds, by NSGA-II for the error-chattering front, then the seed-1
# gains of each rerun on 1000 robots none of them was tuned on (campaign seed 2).
#   bash scripts/fair_tuning.sh [OUT]      (default out/fair_tuning; 40 s on this 2-core VM)
# FAIR_BUDGET, FAIR_NSGA2_BUDGET and FAIR_VALIDATION_RUNS (default 200, 400, 1000)
# shrink it for a quick check. Needs the Release CLI (make run builds it) and
# /usr/bin/python3 (standard library only). Any step that fails or is
# interrupted stops the script with its exit code: no table is printed from an
# unfinished step. An interrupted validation is resumed by the next run.
set -euo pipefail
cd "$(dirname "$0")/.."
BIPED=${BIPED:-build/release/apps/biped/biped}
OUT=${1:-out/fair_tuning}
BUDGET=${FAIR_BUDGET:-200}
NSGA2_BUDGET=${FAIR_NSGA2_BUDGET:-400}
VALIDATION_RUNS=${FAIR_VALIDATION_RUNS:-1000}
CONTROLLERS=(ctc smc hybrid_smc super_twisting)
SCENARIOS=scenarios  # the four files tune_fair_CONTROLLER.yaml
mkdir -p "$OUT"
for c in "${CONTROLLERS[@]}"; do
  for seed in 1 2 3; do
    "$BIPED" tune "$SCENARIOS/tune_fair_$c.yaml" --seed "$seed" --budget "$BUDGET" --out "$OUT/pso_${c}_seed$seed" \
      --no-plots >/dev/null
  done
  "$BIPED" tune "$SCENARIOS/tune_fair_$c.yaml" --algorithm nsga2 --objective 'p95(max_abs_error)' \
    --objective 'p95(chattering)' --budget "$NSGA2_BUDGET" --out "$OUT/nsga2_$c" >/dev/null
done
/usr/bin/python3 scripts/fair_tuning.py "$OUT" --campaign-only "${CONTROLLERS[@]}"  # writes tuned_mc.yaml
# The validation: exit 1 means some robot failed (the campaign's data); anything
# else (2 bad input, 3 output, 130/143 interrupted) stops the script here.
if [ -f "$OUT/validation/resume.json" ] && ! grep -q '"status": "complete"' "$OUT/validation/summary.json" 2>/dev/null; then
  validation=("$BIPED" mc --resume "$OUT/validation" --no-plots)
else
  validation=("$BIPED" mc "$OUT/tuned_mc.yaml" --runs "$VALIDATION_RUNS" --out "$OUT/validation" --no-plots)
fi
rc=0
"${validation[@]}" >/dev/null || rc=$?
if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then
  echo "fair_tuning.sh: the validation campaign stopped (biped mc exit $rc); rerun this script to resume it" >&2
  exit "$rc"
fi
/usr/bin/python3 scripts/fair_tuning.py "$OUT" "${CONTROLLERS[@]}"
