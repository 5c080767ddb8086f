# Evaluation 60 of the fit coninx2011-fit-d06b64488540448884cb, loss 17.89 (results/fit/PLAN.yaml).
# Its reference availabilities measured on it in 1E1Ep (scenarios.procedures.fit_reference).
behaviour:
  cruise_speed: 0.43920063660671754
  wander_turn_max: 1.3330961727071686
  wander_turn_sigma: 0.6665480863535843
body:
  drive:
    model: dynamic
  senses:
    camera:
      far: 9.97683710025414
motivation:
  a_ref_E: 0.621
  a_ref_Ep: 0.6443
  rho0:
    Sleep: 0.5185375549101789
saliences:
  weights:
    Sleep: 0.6249631012361562
    WanderE: 0.43801944654568753
    WanderEp: 0.43801944654568753
