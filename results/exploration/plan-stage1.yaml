# Issue 9 exploration, stage 1 (see PLAN.md): python -m scenarios.study results/exploration/plan-stage1.yaml --out results/exploration/stage1
base: v0.2-table1
conditions: [1E1Ep, 4E1Ep, 1E4Ep]
seeds: 1000-1009
duration_s: 1800
calibrate_seeds: 10
choice: [product-md]
note: |
  Stage 1 of the exploration (PLAN.md): seven variants, seeds 1000-1009, criteria fixed in PLAN.md.
variants:
  legacy: {}
  product:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}}
  product-md:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}}
    arbitration: {blend: most_disinhibited}
  product-md-idle:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}}
    arbitration: {blend: most_disinhibited, idle: wander}
  product-md-log:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}, law: log}
    arbitration: {blend: most_disinhibited}
  product-md-sat:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}, law: saturating}
    arbitration: {blend: most_disinhibited}
  product-md-wake:
    saliences: {sleep_input: product}
    motivation: {rho0: {Sleep: 0.3}, normalise: waking_time}
    arbitration: {blend: most_disinhibited}
