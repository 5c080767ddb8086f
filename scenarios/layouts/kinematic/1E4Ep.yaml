# The shipped 1E4Ep scenario with Stage's kinematic robot (robot/kinematic.py) instead of the wheeled one.
extends: ../1E4Ep.yaml
body:
  drive:
    model: kinematic
