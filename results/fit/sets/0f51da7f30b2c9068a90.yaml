# Evaluation 69 of the fit coninx2011-fit-d06b64488540448884cb, loss 22.14 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.4672382288889299
  wander_turn_max: 1.3270941494640485
  wander_turn_sigma: 0.6635470747320242
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 9.761762599508714
motivation:
  a_ref_E: 0.6315
  a_ref_Ep: 0.6978
  rho0:
    Sleep: 0.5178049426211572
saliences:
  weights:
    Sleep: 0.5631050712535386
    WanderE: 0.4433566103474965
    WanderEp: 0.4433566103474965
