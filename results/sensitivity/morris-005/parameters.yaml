# Variant 'morris-005' of the study in results/sensitivity: the base parameters.yaml with the changes
#   {"motivation": {"k_appetitive": 0.0, "k_sleep": 0.0, "period_s": 10.0, "rho0": {"ApproachE": 0.7, "ApproachEp": 0.7, "WanderE": 0.9, "WanderEp": 0.9}, "rho_max_sleep": 0.9, "rho_min": 0.233333, "window_periods": 16}}
# a_ref_E, a_ref_Ep measured by scenarios.calibrate on this variant's reference robot (3 seeds from 100000, 1800 s)
saliences:
  weights: {WanderEp: 0.38, ApproachEp: 0.75, ReloadEp: 0.75, WanderE: 0.38, ApproachE: 0.75, ReloadE: 0.95, AvoidObstacle: 0.95,
    Sleep: 0.55}
  persistence: {WanderEp: 0.0, ApproachEp: 0.2, ReloadEp: 0.2, WanderE: 0.0, ApproachE: 0.2, ReloadE: 0.6, AvoidObstacle: 0.2,
    Sleep: 0.0}
  avoid_distance_m: 1.5
  sleep_threshold: 0.5
  sleep_input: product
  fc_input: raw
motivation:
  rho0: {WanderEp: 0.9, ApproachEp: 0.7, ReloadEp: 0.9, WanderE: 0.9, ApproachE: 0.7, ReloadE: 0.9, AvoidObstacle: 0.75,
    Sleep: 0.3}
  period_s: 10.0
  window_periods: 16
  count: appearances
  normalise: period
  start_at_reference: false
  a_ref_E: 0.2111
  a_ref_Ep: 0.1889
  law: log
  k_appetitive: 0.0
  k_sleep: 0.0
  rho_min: 0.233333
  rho_max: 0.9
  rho_min_sleep: 0.1
  rho_max_sleep: 0.9
arbitration: {blend: most_disinhibited, idle: stand_still, idle_wander_factor: 0.5}
