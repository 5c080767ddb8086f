"""Errors raised by the simulated body; entry points turn them into one line and exit 2."""


class ScenarioError(ValueError):
    """A scenario file or value is wrong.

    The message always names the file, the key (a dotted path such as
    ``resources.random.E``) and what is allowed, so a CLI can print ``str(err)`` alone.
    """

    def __init__(self, source: str, key: str, message: str):
        self.source = source
        self.key = key
        self.detail = message
        super().__init__(f"{source}: {key}: {message}" if key else f"{source}: {message}")
