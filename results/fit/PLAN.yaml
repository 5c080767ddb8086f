# The fit of issue 20, as results/fit/PLAN.md fixed it (python -m scenarios.fit results/fit/PLAN.yaml --out results/fit)
name: coninx2011-fit
conditions: [1E1Ep, 4E1Ep, 1E4Ep]
seeds: 3000-3019
duration_s: 1800
evaluations: 80
sampler: {seed: 20, startup: 15}
paper_n: 50
floors: {T: 60.0, C_Ep: 0.0002, sleep: 0.02}
knobs:
  drive: {keys: [body.drive.model], choices: [dynamic, kinematic]}
  camera_far: {keys: [body.senses.camera.far], low: 5.0, high: 30.0, log: true}
  cruise_speed: {keys: [behaviour.cruise_speed], low: 0.2, high: 0.5}
  wander_sigma: {keys: {behaviour.wander_turn_sigma: 1.0, behaviour.wander_turn_max: 2.0}, low: 0.3, high: 1.2, log: true}
  wander_weight: {keys: [selection.saliences.weights.WanderE, selection.saliences.weights.WanderEp], low: 0.30, high: 0.46}
  sleep_weight: {keys: [selection.saliences.weights.Sleep], low: 0.40, high: 0.80}
  sleep_rho0: {keys: [selection.motivation.rho0.Sleep], low: 0.15, high: 0.60}
targets:  # Coninx et al., Table 1, model NA (50 environments)
  1E1Ep: {survivors: 11, T: 926.5, C_Ep: 0.0062}
  4E1Ep: {survivors: 37, T: 1591.4, C_Ep: 0.0060, sleep: 0.174}
  1E4Ep: {survivors: 34, T: 1559.5, C_Ep: 0.0057, sleep: 0.287}
