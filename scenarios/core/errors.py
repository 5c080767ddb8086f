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


class SweepFailed(RuntimeError):
    """Every trial of a sweep crashed and none of its plan was there before: nothing to report
    (one line naming errors.jsonl and the first error). Exit 2 when every crash was bad input
    (``bad_input``: a plug-in that breaks its protocol, a bad scenario), else 1."""

    def __init__(self, message: str, bad_input: bool = False):
        super().__init__(message)
        self.bad_input = bad_input


class ConditionsError(InputError):
    """Conditions that cannot be planned together (one given twice, or scenarios whose own
    ``selector:`` or ``duration_s:`` disagree), in one line. ``detail`` is the message without
    its ``conditions:`` prefix, for a command line to put its flag's name before; ``setting``
    names the scenario key that disagrees (None when a condition is given twice)."""

    def __init__(self, detail: str, setting: str | None = None) -> None:
        super().__init__(f"conditions: {detail}")
        self.detail, self.setting = detail, setting
