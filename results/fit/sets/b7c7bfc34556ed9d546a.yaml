# Evaluation 37 of the fit coninx2011-fit-d06b64488540448884cb, loss 22.62 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.46541224038473805
  wander_turn_max: 1.2228612797662581
  wander_turn_sigma: 0.6114306398831291
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 9.122299191541737
motivation:
  a_ref_E: 0.6888
  a_ref_Ep: 0.7337
  rho0:
    Sleep: 0.5191607180055373
saliences:
  weights:
    Sleep: 0.5450417333577228
    WanderE: 0.42542690064542577
    WanderEp: 0.42542690064542577
