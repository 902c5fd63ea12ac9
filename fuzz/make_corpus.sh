#!/usr/bin/env bash
# Seed corpora for the fuzzers: DIR/fuzz_scenario_yaml/ (scenario files) and
# DIR/fuzz_apply_override/ ("path=value" lines, alone or followed by a scenario).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${1:-build/fuzz/corpus}"
mkdir -p "$OUT/fuzz_scenario_yaml" "$OUT/fuzz_apply_override"
for f in scenarios/*.yaml tests/malformed/*.yaml; do cp "$f" "$OUT/fuzz_scenario_yaml/$(basename "$f")"; done
if [ -d fuzz/regressions ]; then cp fuzz/regressions/* "$OUT/fuzz_scenario_yaml/" 2>/dev/null || true; fi
i=0
while IFS= read -r line; do
  [ -z "$line" ] && continue
  i=$((i + 1))
  printf '%s' "$line" >"$OUT/fuzz_apply_override/set-$i"
  { printf '%s\n' "$line"; cat scenarios/paper.yaml; } >"$OUT/fuzz_apply_override/set-paper-$i"
done <<'SETS'
sim.mode=sampled
sim.dt_s=0.0005
controllers[2].smc.phi=0.05
controllers[0].ctc.kp[1]=7
controllers[3].kind=ctc
sim.torque_limit=[50, 60, .inf, 80]
uncertainty.mass_factor[0]=3
uncertainty=none
uncertainty.disturbance=none
model.links[2].mass_kg=20
model.links.torso.length_m=0.5
gait.period_s=0.7
controllers[2].smc.wnn.inputs=[e, de, phase]
controllers[2].smc.wnn.input_scale[5]=1
sim.joint_limits.lower[0]=-1
initial.q_offset=[0, 0.1, 0, 0, 0]
SETS
