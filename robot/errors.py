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


#: Longest quotation of an input value in a message (longer ones are cut, ending in "…").
QUOTE_LIMIT = 60


def quote(value: object, limit: int = QUOTE_LIMIT, plain: bool = False) -> str:
    """``repr(value)`` (or ``str`` when ``plain``) cut to ``limit`` characters, ending in "…".

    Messages quote what the input gave; a hostile input must not turn one error line into
    megabytes, so every quotation goes through here. Line breaks never survive.
    """
    try:
        text = str(value) if plain else repr(value)
    except Exception:  # a repr that fails is no reason to lose the message
        text = f"<{type(value).__name__}>"
    text = text.replace("\r", "\\r").replace("\n", "\\n")
    return text if len(text) <= limit else text[: max(limit - 1, 1)] + "…"
