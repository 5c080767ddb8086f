# Evaluation 71 of the fit coninx2011-fit-d06b64488540448884cb, loss 14.96 (results/fit/PLAN.yaml).
behaviour:
  cruise_speed: 0.4947736417461763
  wander_turn_max: 1.0972745333450413
  wander_turn_sigma: 0.5486372666725207
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 8.981611568137147
motivation:
  rho0:
    Sleep: 0.45555719477793843
saliences:
  weights:
    Sleep: 0.5408590971996037
    WanderE: 0.423007757481242
    WanderEp: 0.423007757481242
