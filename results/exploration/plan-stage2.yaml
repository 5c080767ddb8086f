# Issue 9 exploration, stage 2 (see PLAN.md): the stage-1 plan, plus the choice maps of the best two by (a)-(d)
# (product-md-log: 2 claims; legacy: 1 claim, first of the four 1-claim variants by the tie rule).
#   python -m scenarios.study results/exploration/plan-stage2.yaml --out results/exploration/stage1
# Every sweep is reused from stage 1 (same fingerprints); only the new maps run.
base: v0.2-table1
conditions: [1E1Ep, 4E1Ep, 1E4Ep]
seeds: 1000-1009
duration_s: 1800
calibrate_seeds: 10
choice: [product-md, product-md-log, legacy]
note: |
  Stages 1 and 2 of the exploration (PLAN.md): seven variants, seeds 1000-1009, criteria fixed in PLAN.md;
  choice maps for product-md (stage 1) and for the best two of stage 1 (stage 2).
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
