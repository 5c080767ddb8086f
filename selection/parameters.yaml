# Parameters of the saliences, the adaptive motivation and the arbitration: the one file for them.
#
# Loaded by selection.load_parameters() (yaml.safe_load) into frozen dataclasses,
# SalienceParams, MotivationParams and ArbitrationParams. A named parameter set
# (selection/presets/NAME.yaml, or any YAML file; `--parameters` on every command) is
# layered on top of this file, and a scenario's `selection:` overrides on top of both. A scenario overrides single keys, e.g.
#   load_parameters(overrides={"saliences": {"weights": {"Sleep": 0.6}}})
# and an unknown key raises an error naming the allowed ones. Per-channel values are
# mappings by channel name (selection/channels.yaml, the channel table); a partial mapping
# overrides only those channels.
#
# Provenance: [seed] Coninx, Guillot & Girard; [2008] Girard et al. 2008 Appendix B, printed on a
# 0-1000 scale and divided by 1000 here; [ours] a choice the papers leave open.

saliences:
  # salience_i = w_i * g(s_i, rho_i) + c_i * FC_i      [seed Eq. 1, 2008 Appendix B]
  weights:                 # w_i
    WanderEp: 0.38         # [ours] 2008's single constant Wander (380), split by need (see s_i below)
    ApproachEp: 0.75       # [2008]
    ReloadEp: 0.75         # [2008]
    WanderE: 0.38          # [ours] as WanderEp
    ApproachE: 0.75        # [2008]
    ReloadE: 0.95          # [2008] ReloadOnE 950
    AvoidObstacle: 0.95    # [2008]
    Sleep: 0.55            # [2008]
  persistence:             # c_i, gain of the channel's own FC output fed back into its salience
    WanderEp: 0.0          # [2008] Wander had none
    ApproachEp: 0.2        # [2008]
    ReloadEp: 0.2          # [2008]
    WanderE: 0.0
    ApproachE: 0.2         # [2008]
    ReloadE: 0.6           # [2008]
    AvoidObstacle: 0.2     # [2008]
    Sleep: 0.0             # [2008]
  # s_i: the input form each channel's row of selection/channels.yaml names; the forms are written
  # once, in selection/inputs.py (all s_i lie in [0, 1]).
  avoid_distance_m: 1.5    # d [2008]: front readings closer than this raise AvoidObstacle
  # Sleep's input [2008: thresholded at theta]. The seed: "Sleep is then in competition with
  # WanderE or ApproachE, whose rho is also high", which needs a Sleep input that is not zero
  # where those drives are active; `product` is that reading.
  sleep_input: product     # thresholded | product   [chosen on exploration seeds: results/exploration]
  sleep_threshold: 0.5     # theta [2008]: with `thresholded`, Sleep needs E * Ep above this
  # What the frontal cortex receives as its salience input [ours; not stated anywhere]:
  #   raw  = w_i g(s_i, rho_i)            (default; the persistence loop closes only through the BG)
  #   full = w_i g(s_i, rho_i) + c_i FC_i (FC also gets its own feedback: much stronger hysteresis)
  fc_input: raw

motivation:
  # Initial rho_i of g(s_i, rho_i) [ours], chosen so that the non-adaptive robot (model NA)
  # survives in (1 E, 1 Ep); 0.5 is linear (no bias), above 0.5 overstresses the drive.
  # Why so steep: the CBG (8 channels, paper configuration) selects a lone channel only
  # when its salience exceeds about 0.27, and a channel of 0.38 (2008's Wander) loses to
  # one of 0.6 or more. The products of the s_i forms are small when a need is partly met
  # (ReloadE at E = 0.85, Ep = 0.5: s = 0.075), so with rho = 0.5 the robot idles, leaves
  # reloads half done and starves (0 of 20 seeds survive 30 min of 1E1Ep:
  # scenarios/layouts/1E1Ep_linear_rho.yaml); with the values below 17 of 20 survived (v0.2; 15 of 20 with the issue-9 default)
  # (scenarios.calibrate). 2008 reached the same steepness with tanh(8x) sigmoids.
  rho0:
    WanderEp: 0.85         # fixed points of the adaptation: the rho laws move these...
    ApproachEp: 0.8
    ReloadEp: 0.9          # ...not these: a reload, once begun, is worth finishing [seed]
    WanderE: 0.85
    ApproachE: 0.8
    ReloadE: 0.9
    AvoidObstacle: 0.75    # steep, as 2008's tanh(8x) wrapping: avoid as soon as a wall is within d
    Sleep: 0.3             # with the product input [derived, not fitted: the rho at which the reference
                           #   robot starts sleeping at the E*Ep where 2008's thresholded form at 0.5 does;
                           #   0.5 with sleep_input: thresholded (preset v0.2-table1)]
  # Availability a_X: resource sightings counted over each period, averaged over the last
  # window_periods completed periods [seed: 25 s periods, "a moving average of the last counts"].
  period_s: 25.0           # [seed]
  window_periods: 8        # [ours] K, the moving-average length (8 x 25 s = 200 s)
  count: appearances       # [ours] appearances: rising edges of the per-frame blob count,
                           #   sum of max(n_t - n_(t-1), 0); frames: decision cycles with the colour seen
                           #   [seed: "the number of times each type of resource appears in its field of view"]
  normalise: period        # [ours] period: the count of each period; waking_time: scaled to a whole
                           #   period awake, count * period / (time not asleep), so sleep is not read
                           #   as scarcity (a period slept through is left out)
  start_at_reference: false  # [ours] true: the moving average starts as window_periods x a_ref;
                           #   false: the mean of the periods completed so far (a_ref before the first)
  # Reference availabilities, sightings per period in (1 E, 1 Ep) with rho0.
  # Measured, not chosen: `python -m scenarios.calibrate --seeds 20 --write` (model NA in
  # 1E1Ep, seeds 100000-100019, 30 min, 1311 periods; sd about 0.6 per period; 15 of the 20 survived)
  # wrote them, for the default below (v0.2-table1: 0.4905, 0.4806).
  a_ref_E: 0.4836
  a_ref_Ep: 0.4836
  # The rho laws [seed: "linearly decrease with the availability of their related resource",
  # "rho_Sleep linearly grows with both a_Ep and a_E"; form options, slopes and bounds ours],
  # with x_X = a_X / a_ref_X and phi the law's form:
  #   linear: phi(x) = x - 1;  log: phi(x) = ln(max(x, 0.001));  saturating: phi(x) = tanh(x - 1)
  #   rho_WanderX, rho_ApproachX = clip(rho0 - k_appetitive phi(x_X), rho_min, rho_max)
  #   rho_Sleep = clip(rho0 + k_sleep (phi(x_E) + phi(x_Ep)), rho_min_sleep, rho_max_sleep)
  #   rho_ReloadE, rho_ReloadEp, rho_AvoidObstacle stay at rho0
  law: log                 # linear | log | saturating   [chosen on exploration seeds: results/exploration:
                           #   with the linear reading (the paper's word) model A starved in 4E1Ep (10 -> 5 of
                           #   10 survivors), with log it did not (10 -> 8); see docs/results/parameters.md, "How the default was chosen"]
  k_appetitive: 0.1
  k_sleep: 0.1
  rho_min: 0.1             # bounds of the appetitive group (WanderX, ApproachX)
  rho_max: 0.9
  rho_min_sleep: 0.1       # bounds of Sleep
  rho_max_sleep: 0.9

arbitration:
  # [ours; selection/arbitration_params.py] 2008 §5.1: movement commands "blended by efficiency".
  blend: most_disinhibited # sum | mean | most_disinhibited (goal-directed winner alone, avoidance added)
                           #   [chosen on exploration seeds: results/exploration; sum in v0.2]
  idle: stand_still        # stand_still | wander: what the robot does when no channel is selected
  idle_wander_factor: 0.5  # with idle: wander, the share of the wander command it moves at
