# Evaluation 38 of the fit coninx2011-fit-d06b64488540448884cb, loss 23.37 (results/fit/PLAN.yaml).
behaviour:
  cruise_speed: 0.4748547757387096
  wander_turn_max: 1.1831874876970363
  wander_turn_sigma: 0.5915937438485181
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 9.119655665334548
motivation:
  rho0:
    Sleep: 0.421401795349092
saliences:
  weights:
    Sleep: 0.529508929674732
    WanderE: 0.41557105703566266
    WanderEp: 0.41557105703566266
