"""Errors that the CLI edge turns into one-line messages and exit codes."""


class InputError(ValueError):
    """Bad user input: printed as one line naming the field and the value; exit code 2."""

    def __init__(self, field: str, value, problem: str):
        self.field = field
        self.value = value
        self.problem = problem
        text = f"{field}: {problem} (got {_short(value)})"
        super().__init__(text.replace("\r", "\\r").replace("\n", "\\n"))  # always one line


def _short(value, limit: int = 80) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
