# The channel table: every action channel of the survival task, in channel order (the order of every
# per-channel array: saliences, GPi, efficiencies, rho, the recorder's columns).
#
# Loaded by selection.channels.load_channels (strict: unknown keys or values are errors naming this
# file, the row and the allowed values). Everything per-channel is derived from here: the salience
# inputs (selection/inputs.py), the behaviour each channel drives (behaviours/registry.py), the
# arbitration classes (scenarios/cycle/arbitration.py, from `kind`), the rho laws' channel sets
# (selection/rho_laws.py, from `kind` and `resource`), the if-then-else rule
# (selection/if_then_else.py) and the figures' colours. Per-channel parameters (weight, persistence,
# rho0) are keyed by channel name in selection/parameters.yaml.
#
# Columns:
#   name       the channel's name (unique; the key of every per-channel parameter)
#   kind       appetitive | consumptive | avoidance | rest
#   behaviour  wander | approach | avoid | stop
#   input      the salience input s_i: need_wander | approach | reload | avoid | sleep | constant
#              (constant takes `value:`, the s_i in [0, 1])
#   resource   the resource type it serves (E, Ep), or null for avoidance and rest; the table's resources
#              are those served, in the order E, Ep (of every per-resource record: availabilities, counts)
#   colour     its colour in figures (#rrggbb)
#
# Coninx, Guillot & Girard §2.2 (their order): WanderEp, ApproachEp, ReloadEp, WanderE, ApproachE,
# ReloadE, AvoidObstacle, Sleep.
channels:
  - {name: WanderEp,      kind: appetitive,  behaviour: wander,   input: need_wander, resource: Ep,   colour: "#9ecae1"}
  - {name: ApproachEp,    kind: appetitive,  behaviour: approach, input: approach,    resource: Ep,   colour: "#4292c6"}
  - {name: ReloadEp,      kind: consumptive, behaviour: stop,     input: reload,      resource: Ep,   colour: "#08306b"}
  - {name: WanderE,       kind: appetitive,  behaviour: wander,   input: need_wander, resource: E,    colour: "#fcbba1"}
  - {name: ApproachE,     kind: appetitive,  behaviour: approach, input: approach,    resource: E,    colour: "#ef3b2c"}
  - {name: ReloadE,       kind: consumptive, behaviour: stop,     input: reload,      resource: E,    colour: "#67000d"}
  - {name: AvoidObstacle, kind: avoidance,   behaviour: avoid,    input: avoid,       resource: null, colour: "#807dba"}
  - {name: Sleep,         kind: rest,        behaviour: stop,     input: sleep,       resource: null, colour: "#41ab5d"}
