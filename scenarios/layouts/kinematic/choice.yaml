# The shipped choice scenario with Stage's kinematic robot (robot/kinematic.py) instead of the wheeled one.
extends: ../choice.yaml
body:
  drive:
    model: kinematic
