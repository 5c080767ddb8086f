# The behavioural choice arena (Coninx et al., Fig. 5): the robot faces one E and one
# Ep resource at equal distance (3.04 m, bearings +/-15 degrees), both in view of its
# 60-degree camera. E and Ep are set per cell by the choice test (--E, --Ep).
name: choice
arena:
  size: 15.0
resources:
  placed:
    - {type: E, position: [2.94, 0.79]}
    - {type: Ep, position: [2.94, -0.79]}
robot:
  position: [0.0, 0.0]
  yaw_deg: 0.0
  E: 0.5
  Ep: 0.5
duration_s: 60        # a cell ends when the robot is on a resource, or after this
