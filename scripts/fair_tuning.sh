#!/usr/bin/env bash
# Regenerates docs/TUNING.md's fair tuned comparison: CTC with integral action,
# classical SMC, the hybrid WNN-SMC and super-twisting, each tuned by PSO with
# the same budget on the same 32 robots (scenarios/tune_fair_*.yaml) for three
# optimiser seeds, by NSGA-II for the error-chattering front, then the seed-1
# gains of each rerun on 1000 robots none of them was tuned on (campaign seed 2).
#   bash scripts/fair_tuning.sh [OUT]      (default out/fair_tuning; 3 min 49 s on this 2-core VM)
# Needs the Release CLI (make run builds it) and /usr/bin/python3 (standard library only).
set -euo pipefail
cd "$(dirname "$0")/.."
BIPED=${BIPED:-build/release/apps/biped/biped}
OUT=${1:-out/fair_tuning}
CONTROLLERS=(ctc smc hybrid_smc super_twisting)
SCENARIOS=scenarios  # the four files tune_fair_CONTROLLER.yaml
mkdir -p "$OUT"
for c in "${CONTROLLERS[@]}"; do
  for seed in 1 2 3; do
    "$BIPED" tune "$SCENARIOS/tune_fair_$c.yaml" --seed "$seed" --out "$OUT/pso_${c}_seed$seed" --no-plots >/dev/null
  done
  "$BIPED" tune "$SCENARIOS/tune_fair_$c.yaml" --algorithm nsga2 --objective 'p95(max_abs_error)' \
    --objective 'p95(chattering)' --budget 400 --out "$OUT/nsga2_$c" >/dev/null
done
/usr/bin/python3 scripts/fair_tuning.py "$OUT" "${CONTROLLERS[@]}" >/dev/null  # writes tuned_mc.yaml
"$BIPED" mc "$OUT/tuned_mc.yaml" --out "$OUT/validation" --no-plots >/dev/null || true  # exit 1: some robot failed
/usr/bin/python3 scripts/fair_tuning.py "$OUT" "${CONTROLLERS[@]}"
