# Evaluation 9 of the fit coninx2011-fit-d06b64488540448884cb, loss 18.71 (results/fit/PLAN.yaml).
behaviour:
  cruise_speed: 0.41093015961259094
  wander_turn_max: 1.2463503044677464
  wander_turn_sigma: 0.6231751522338732
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 9.273398310217042
motivation:
  rho0:
    Sleep: 0.4234951857382291
saliences:
  weights:
    Sleep: 0.5073162534700413
    WanderE: 0.4054907128928911
    WanderEp: 0.4054907128928911
