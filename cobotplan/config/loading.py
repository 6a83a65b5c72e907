"""YAML loading with one-line errors that name the field and the value."""
import re
from pathlib import Path

import yaml
from pydantic import BaseModel, ValidationError

from cobotplan.errors import InputError


# libyaml's parser where PyYAML was built with it: 6x faster on a cell, the same documents and errors
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _UniqueKeyLoader(_SAFE_LOADER):
    """A safe loader that refuses a mapping key given twice (PyYAML keeps the last one silently)."""


def _mapping(loader: _SAFE_LOADER, node: yaml.MappingNode, deep: bool = False):
    loader.flatten_mapping(node)
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            duplicate = key in seen
        except TypeError:  # an unhashable key: let the constructor report it
            break
        if duplicate:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        seen.add(key)
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)
# YAML 1.1 (PyYAML) reads 5e-06 as a string: a float needs a dot there. Users write floats the YAML 1.2 way,
# as every JSON and C parser reads them: a mantissa without a dot is a float too where an exponent follows.
_UniqueKeyLoader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$"),
                                       list("-+0123456789"))


def load_yaml(path: Path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise InputError(str(path), str(path), "no such file")
    if path.stat().st_size > 16 * 2**20:
        raise InputError(str(path), path.stat().st_size, "larger than 16 MiB: not a config")
    try:
        data = yaml.load(path.read_bytes().decode("utf-8"), Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader
    except UnicodeDecodeError:
        raise InputError(str(path), "<binary>", "not a UTF-8 text file") from None
    except RecursionError:
        raise InputError(str(path), "<nesting>", "nested too deeply: not a config") from None
    except yaml.YAMLError as exc:
        if "maximum nesting depth" in str(getattr(exc, "problem", "")):  # libyaml's own recursion limit
            raise InputError(str(path), "<nesting>", "nested too deeply: not a config") from None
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
    except RecursionError:
        raise InputError(source, "<nesting>", "nested too deeply: not a config") from None
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = ".".join(str(p) for p in err["loc"]) or "<root>"
        msg = err["msg"]
        if err["type"] == "extra_forbidden":
            msg = "unknown key"
        elif err["type"] == "value_error":
            msg = msg.removeprefix("Value error, ")
        raise InputError(f"{source}: {loc}", err.get("input"), msg) from None


def cell_files(paths: list[Path]) -> list[Path]:
    """Cell configs named directly, or every *.yaml / *.yml in a named directory."""
    files = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(list(p.glob("*.yaml")) + list(p.glob("*.yml")))
            if not found:
                raise InputError("CELL", str(p), "directory holds no *.yaml cell")
            files += found
        else:
            files.append(p)
    return files
