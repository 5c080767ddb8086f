# The parameter set of the pillars arena: the packaged defaults, with the reference
# availabilities of this arena's own reference robot (model NA), measured by
#   python -m scenarios.calibrate --reference examples/pillars.yaml --parameters examples/pillars-params.yaml --seeds 10 --write
motivation:
  a_ref_E: 1.7407
  a_ref_Ep: 1.3571
