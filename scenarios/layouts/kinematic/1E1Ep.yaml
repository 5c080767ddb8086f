# The shipped 1E1Ep scenario with Stage's kinematic robot (robot/kinematic.py) instead of the wheeled one.
extends: ../1E1Ep.yaml
body:
  drive:
    model: kinematic
