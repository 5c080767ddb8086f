# Ablation: the (1 E, 1 Ep) condition with a linear g (rho = 0.5) on every appetitive and
# consumptive channel, to show why selection/parameters.yaml overstresses the drives.
# 0 of 20 seeds survive 30 min with it (docs/results/parameters.md).
name: 1E1Ep_linear_rho
arena: {size: 15.0}
resources:
  random: {E: 1, Ep: 1}
robot: {position: random, yaw_deg: random, E: 1.0, Ep: 0.0}
duration_s: 1800
selection:
  motivation:
    rho0: {WanderEp: 0.5, ApproachEp: 0.5, ReloadEp: 0.5, WanderE: 0.5, ApproachE: 0.5, ReloadE: 0.5}
