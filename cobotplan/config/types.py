"""Field types shared by the config schemas: strict numbers and names that are safe as file names."""
import re
from typing import Annotated

from pydantic import AfterValidator, Field

# A robot cell spans metres; anything beyond this is a unit error (mm typed as m) or a typo.
MAX_COORDINATE_M = 100.0
NAME_RULE = "letters, digits, '_', '.', '-', at most 64 characters, not starting with '.' or '-'"
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,63}")


def check_name(text: str) -> str:
    """Names become file and folder names (trajectories/<move>.csv): identifiers only, never a path."""
    if not _NAME.fullmatch(text):
        raise ValueError(f"must be a name: {NAME_RULE}")
    return text


# strict: YAML's true is not 1.0, "1" is not 1, and a !!binary value is not a name
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Count = Annotated[int, Field(strict=True)]
Name = Annotated[str, Field(strict=True), AfterValidator(check_name)]
