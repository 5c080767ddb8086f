# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Tutorial: a trial, a sweep, a selector of your own, and the Gymnasium environment
#
# This notebook is a jupytext percent-format script (`docs/tutorial.py`): open it in Jupyter
# (`jupytext --to notebook docs/tutorial.py`) or run it as it is with `python docs/tutorial.py`.
# `tests/test_tutorial.py` executes it with nbclient on every CI run, on short trials.
# `TUTORIAL_SECONDS` sets how long each trial lives (default 120 s of simulated time; the
# paper's trials last 1800 s).

# %%
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

SECONDS = float(os.environ.get("TUTORIAL_SECONDS", "120"))
WORK = Path(tempfile.mkdtemp(prefix="tutorial-"))
print(f"trials of {SECONDS:g} s, files in {WORK}")

# %% [markdown]
# ## 1. One trial and its time course
#
# A trial is a scenario (a YAML layout: the arena, the resources, the robot's start), a seed
# (which decides the random layout and the behaviours' noise) and a model: NA (ρ frozen) or
# A (the adaptive motivation moves ρ). `run_trial` runs the sense–select–act loop, 100 ms per
# decision cycle, until E runs out or the time is up; `record=` keeps every signal of every
# cycle.

# %%
from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.analysis.figures import time_course
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording

scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
result = run_trial(TrialConfig(scenario, seed=3, adaptive=True, duration_s=SECONDS, record=WORK / "trial.npz"))
print(f"survived: {result.survived}, lived {result.survival_time_s:.1f} s, C_Ep = {result.ep_consumption_rate:.4f}")
print({action: f"{share:.0%}" for action, share in result.action_share.items() if share > 0})

# %% [markdown]
# The recording holds E, Ep, the saliences, the GPi of every channel, the action that took
# effect and the motivation's ρ, cycle by cycle. `time_course` draws them.

# %%
recording = load_recording(WORK / "trial.npz")
print(sorted(recording)[:12], len(recording["time_s"]), "cycles")
figure = time_course(recording, WORK / "trial.png", "4E1Ep, seed 3, model A")

# %%
from IPython.display import Image, display

display(Image(filename=str(figure)))

# %% [markdown]
# ## 2. A small sweep and the paper's claims
#
# A sweep runs every condition × seed × model, each trial fingerprinted, into one folder
# (resumable: run it again and nothing is recomputed). The claims scorecard scores the paper's
# five claims from the records alone; with two environments per condition the verdicts are
# noise, so read this as a demonstration of the machinery, not of the result
# (`results/table1/claims.md` is the real one, 50 environments).

# %%
from scenarios.analysis.scorecard import scorecard
from scenarios.analysis.scorecard_render import summary_table
from scenarios.procedures.sweep import run_sweep
from scenarios.procedures.sweep_plan import make_plan
from scenarios.store.result_files import read_folder

plan = make_plan(["1E1Ep", "4E1Ep", "1E4Ep"], seeds=[1000, 1001], duration=SECONDS)
run_sweep(WORK / "sweep", plan, workers=1, progress=False)
records = read_folder(WORK / "sweep")
print(len(records), "trials")
card = scorecard(records)
print(summary_table(card))

# %% [markdown]
# ## 3. A selector of your own
#
# Any class with the selector protocol (`selection/plugins.py`) runs wherever the CBG does,
# named `module:Class`. This one keeps the highest salience, with a little hysteresis.

# %%
(WORK / "my_models.py").write_text('''
import numpy as np
from selection import Decision


class Greedy:
    """The highest salience wins, and keeps a lead of 0.05 once it has won."""

    def __init__(self, n_channels):
        self.n = n_channels
        self.reset()

    def reset(self):
        self.last = np.zeros(self.n)
        self.winner = None

    @property
    def feedback(self):  # what the next cycle's saliences may read back (here: the last winner)
        return self.last

    def decide(self, saliences, percept=None, fc_input=None):
        s = np.asarray(saliences, float).copy()
        if self.winner is not None:
            s[self.winner] += 0.05
        self.winner = int(np.argmax(s))
        self.last = np.zeros(self.n)
        self.last[self.winner] = 1.0
        return Decision(None, self.last, self.last > 0)
''')
sys.path.insert(0, str(WORK))
greedy = run_trial(TrialConfig(scenario, seed=3, selector="my_models:Greedy", duration_s=SECONDS))
print(f"Greedy: lived {greedy.survival_time_s:.1f} s; the CBG (model A above): {result.survival_time_s:.1f} s")

# %% [markdown]
# ## 4. The Gymnasium environment
#
# The same trial, stepped by an agent: one `step` is one decision cycle. In the `"discrete"`
# mode the action is one of the eight channels; a random agent lives as long as its E lasts.

# %%
import gymnasium

import scenarios.cycle.gym_env  # noqa: F401 (registers AdaptiveMotivation/Survival-v0)

env = gymnasium.make("AdaptiveMotivation/Survival-v0", scenario="4E1Ep", action_mode="discrete", duration_s=SECONDS)
obs, info = env.reset(seed=3)
total, done = 0.0, False
while not done:
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    total, done = total + reward, terminated or truncated
env.close()
print(f"a random agent lived {total:.1f} s (E = {info['E']:.3f} at the end)")
print("observation keys:", sorted(obs))
assert np.isfinite(total)
