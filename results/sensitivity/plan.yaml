base: /work/main/selection/parameters.yaml
conditions:
- 1E1Ep
- 4E1Ep
- 1E4Ep
seeds: 1030,1031,1032
duration_s: 1800.0
calibrate_seeds: 3
choice: []
note: 'Written by scenarios.sensitivity: the one-at-a-time variants and the Morris
  points.'
variants:
  base: {}
  oat-sleep_input-thresholded:
    saliences:
      sleep_input: thresholded
  oat-law-linear:
    motivation:
      law: linear
  oat-law-saturating:
    motivation:
      law: saturating
  oat-count-frames:
    motivation:
      count: frames
  oat-normalise-waking_time:
    motivation:
      normalise: waking_time
  oat-start_at_reference-true:
    motivation:
      start_at_reference: true
  oat-idle-wander:
    arbitration:
      idle: wander
  oat-blend-sum:
    arbitration:
      blend: sum
  oat-blend-mean:
    arbitration:
      blend: mean
  morris-000:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.2
      rho_min: 0.5
      rho_max_sleep: 0.633333
      rho0:
        ApproachE: 0.9
        ApproachEp: 0.9
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 7
      period_s: 10.0
  morris-001:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.0
      rho_min: 0.5
      rho_max_sleep: 0.633333
      rho0:
        ApproachE: 0.9
        ApproachEp: 0.9
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 7
      period_s: 10.0
  morris-002:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.633333
      rho0:
        ApproachE: 0.9
        ApproachEp: 0.9
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 7
      period_s: 10.0
  morris-003:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.633333
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 7
      period_s: 10.0
  morris-004:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.633333
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 16
      period_s: 10.0
  morris-005:
    motivation:
      k_appetitive: 0.0
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.9
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 16
      period_s: 10.0
  morris-006:
    motivation:
      k_appetitive: 0.2
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.9
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.9
        WanderEp: 0.9
      window_periods: 16
      period_s: 10.0
  morris-007:
    motivation:
      k_appetitive: 0.2
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.9
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.7
        WanderEp: 0.7
      window_periods: 16
      period_s: 10.0
  morris-008:
    motivation:
      k_appetitive: 0.2
      k_sleep: 0.0
      rho_min: 0.233333
      rho_max_sleep: 0.9
      rho0:
        ApproachE: 0.7
        ApproachEp: 0.7
        WanderE: 0.7
        WanderEp: 0.7
      window_periods: 16
      period_s: 36.666667
  morris-009:
    motivation:
      k_appetitive: 0.3
      k_sleep: 0.2
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.8
        ApproachEp: 0.8
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 16
      period_s: 50.0
  morris-010:
    motivation:
      k_appetitive: 0.3
      k_sleep: 0.2
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.8
        ApproachEp: 0.8
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 7
      period_s: 50.0
  morris-011:
    motivation:
      k_appetitive: 0.3
      k_sleep: 0.0
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.8
        ApproachEp: 0.8
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 7
      period_s: 50.0
  morris-012:
    motivation:
      k_appetitive: 0.3
      k_sleep: 0.0
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.8
        ApproachEp: 0.8
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 7
      period_s: 23.333333
  morris-013:
    motivation:
      k_appetitive: 0.1
      k_sleep: 0.0
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.8
        ApproachEp: 0.8
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 7
      period_s: 23.333333
  morris-014:
    motivation:
      k_appetitive: 0.1
      k_sleep: 0.0
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.6
        ApproachEp: 0.6
        WanderE: 0.6
        WanderEp: 0.6
      window_periods: 7
      period_s: 23.333333
  morris-015:
    motivation:
      k_appetitive: 0.1
      k_sleep: 0.0
      rho_min: 0.366667
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.6
        ApproachEp: 0.6
        WanderE: 0.8
        WanderEp: 0.8
      window_periods: 7
      period_s: 23.333333
  morris-016:
    motivation:
      k_appetitive: 0.1
      k_sleep: 0.0
      rho_min: 0.1
      rho_max_sleep: 0.5
      rho0:
        ApproachE: 0.6
        ApproachEp: 0.6
        WanderE: 0.8
        WanderEp: 0.8
      window_periods: 7
      period_s: 23.333333
  morris-017:
    motivation:
      k_appetitive: 0.1
      k_sleep: 0.0
      rho_min: 0.1
      rho_max_sleep: 0.766667
      rho0:
        ApproachE: 0.6
        ApproachEp: 0.6
        WanderE: 0.8
        WanderEp: 0.8
      window_periods: 7
      period_s: 23.333333
