# Evaluation 83 of the fit coninx2011-fit-d06b64488540448884cb, loss 12.62 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.4963453284845949
  wander_turn_max: 0.9942933311789662
  wander_turn_sigma: 0.4971466655894831
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 8.93873414331369
motivation:
  a_ref_E: 0.7051
  a_ref_Ep: 0.8362
  rho0:
    Sleep: 0.528746344743983
saliences:
  weights:
    Sleep: 0.52832585070912
    WanderE: 0.4123246653625287
    WanderEp: 0.4123246653625287
