# Evaluation 52 of the fit coninx2011-fit-d06b64488540448884cb, loss 22.76 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.4347358970736327
  wander_turn_max: 1.2232024933040688
  wander_turn_sigma: 0.6116012466520344
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 11.611864116555731
motivation:
  a_ref_E: 0.56
  a_ref_Ep: 0.611
  rho0:
    Sleep: 0.5295975075225665
saliences:
  weights:
    Sleep: 0.5766990827834415
    WanderE: 0.4265042910910133
    WanderEp: 0.4265042910910133
