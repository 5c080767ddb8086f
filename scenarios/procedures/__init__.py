"""The paper's procedures as library functions (Coninx et al. §2.2-2.3, Figs. 5-6).

- `conditions`: run the trials of one resource condition (seeds x model) in parallel;
- `calibration`: the reference availabilities a_ref_E, a_ref_Ep of the adaptive motivation;
- `exposure`: rho after exposure to a condition, shipped, cached or computed;
- `choice`: one choice-test cell (in the arena and in its mirror image); `choice_grid`: the E x Ep grid.

Each function takes plain values (condition names, seeds, a parameter set) and returns typed
results or plain data; bad input raises `scenarios.core.errors.InputError` or
`robot.errors.ScenarioError`, never a command-line error. The command-line modules
(`scenarios.exposure`, `scenarios.calibrate`, `scenarios.choice_test`, `scenarios.experiment`)
parse flags and call these.
"""
