# Evaluation 80 of the fit coninx2011-fit-d06b64488540448884cb, loss 14.75 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.4804908821023134
  wander_turn_max: 1.1137216304652173
  wander_turn_sigma: 0.5568608152326087
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 8.671532603814999
motivation:
  a_ref_E: 0.708
  a_ref_Ep: 0.7216
  rho0:
    Sleep: 0.4970506373690492
saliences:
  weights:
    Sleep: 0.5617331871683692
    WanderE: 0.4201723578475035
    WanderEp: 0.4201723578475035
