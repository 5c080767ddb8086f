# A worked example (docs/guides/own-arena.md):
# a 12 x 12 m arena with four pillars, two E and two Ep resources placed at random.
name: pillars
arena:
  size: 12.0
obstacles:                       # boxes: centre (x, y) and size (x, y), m
  - {position: [-3.0, -3.0], size: [1.0, 1.0]}
  - {position: [3.0, -3.0], size: [1.0, 1.0]}
  - {position: [-3.0, 3.0], size: [1.0, 1.0]}
  - {position: [3.0, 3.0], size: [1.0, 1.0]}
resources:
  random: {E: 2, Ep: 2}
  wall_clearance: 1.0
  min_separation: 1.0
robot: {position: random, yaw_deg: random, E: 1.0, Ep: 0.0}
duration_s: 1800
