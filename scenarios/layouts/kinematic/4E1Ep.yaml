# The shipped 4E1Ep scenario with Stage's kinematic robot (robot/kinematic.py) instead of the wheeled one.
extends: ../4E1Ep.yaml
body:
  drive:
    model: kinematic
