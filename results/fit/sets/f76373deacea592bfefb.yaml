# Evaluation 72 of the fit coninx2011-fit-d06b64488540448884cb, loss 20.05 (results/fit/PLAN.yaml).
behaviour:
  cruise_speed: 0.49112783850785297
  wander_turn_max: 1.07521875219787
  wander_turn_sigma: 0.537609376098935
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 8.22414939742109
motivation:
  rho0:
    Sleep: 0.514460442846207
saliences:
  weights:
    Sleep: 0.5079838195343488
    WanderE: 0.41440500960352594
    WanderEp: 0.41440500960352594
