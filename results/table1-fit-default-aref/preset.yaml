# The robot fitted to the paper's non-adaptive column (issue 20, results/fit/PLAN.yaml).
# The best of the 80 evaluations of the fit coninx2011-fit-d06b64488540448884cb: evaluation 83, loss 12.62, on exploration seeds 3000..3019.
# Validated as model NA on seeds 3100..3149 (results/fit/validation.md): misses 1E1Ep T, 1E1Ep survivors, 1E4Ep T: the defaults stay, and this preset is the fitted robot.
# Written by python -m scenarios.fit_check results/fit/PLAN.yaml --out results/fit --stage preset; not edited by hand (tests/test_fit_preset.py).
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
  rho0:
    Sleep: 0.528746344743983
saliences:
  weights:
    Sleep: 0.52832585070912
    WanderE: 0.4123246653625287
    WanderEp: 0.4123246653625287
