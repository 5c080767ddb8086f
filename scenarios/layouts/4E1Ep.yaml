# The (4 E, 1 Ep) condition of Coninx et al. (Table 1): a 15 x 15 m walled arena,
# resources placed at random from the trial's seed (centres >= 1 m from the walls,
# >= 1 m apart), the robot starting at a random pose with E = 1 and Ep = 0.
name: 4E1Ep
arena:
  size: 15.0          # m, side of the square [seed]
  wall_height: 0.5
  wall_thickness: 0.1
resources:
  random: {E: 4, Ep: 1}
  wall_clearance: 1.0 # m [Girard et al. 2008]
  min_separation: 1.0 # m, centre to centre [ours]
  size: 0.5           # m [2008]
robot:
  position: random
  yaw_deg: random
  E: 1.0
  Ep: 0.0
duration_s: 1800      # 30 min [seed]
