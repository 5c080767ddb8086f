"""The errors library layers raise, which the command line turns into one line and an exit code.

`InputError` is a bad value met below the command line: a rho file that does not give every
channel, a study plan with an unknown key, a calibration that completed no period. Its
message names the file or the value and what is allowed, on one line; the command-line
layer (`scenarios.cli.run`) prints it and exits 2, as it does for a bad flag.
"""


class InputError(ValueError):
    """Bad input found by a library layer (one line: file or value, key, allowed values)."""


class ResultsFileError(InputError):
    """A results file (results.jsonl, manifest.json, claims.json, a log, ...) that cannot be used:
    a folder in its place, unreadable, not UTF-8, not JSON or cut short, or not of its shape.
    One line naming the file and what is wrong: exit 2."""


class SettingsMismatch(InputError):
    """A sweep folder holds another experiment (one line naming what differs): exit 2."""


class SweepWriteError(RuntimeError):
    """A finished trial's result could not be written; the sweep stopped, nothing is lost: exit 1."""
