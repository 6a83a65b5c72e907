"""YAML loading with one-line errors that name the field and the value."""
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from cobotplan.errors import InputError


def load_yaml(path: Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(str(path), str(path), "no such file")
    try:
        data = yaml.safe_load(path.read_bytes().decode("utf-8"))
    except UnicodeDecodeError:
        raise InputError(str(path), "<binary>", "not a UTF-8 text file") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark else ""
        raise InputError(f"{path}{where}", getattr(exc, "problem", "?"), "malformed YAML") from None
    if data is None:
        raise InputError(str(path), "", "the file is empty")
    if not isinstance(data, dict):
        raise InputError(str(path), type(data).__name__, "the top level must be a mapping")
    return data


def validate(model: type[BaseModel], data: dict, source: str):
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = ".".join(str(p) for p in err["loc"]) or "<root>"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        raise InputError(f"{source}: {loc}", err.get("input"), msg) from None
