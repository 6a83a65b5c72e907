"""A move's plan as data: JSON for its structure, an uncompressed npz for its arrays.

Nothing in an entry can name code to run. The schema is the plan's own type annotations: a data type may
appear only if MovePlan's fields reach it, each is built from exactly its fields, and every field's value
must match its annotation when read back. Arrays are read with allow_pickle=False and none may be of
object dtype. Anything else is an EntryError, which the cache takes as a miss.
"""
import dataclasses
import enum
import io
import json
import types
import typing
import zipfile
from functools import lru_cache

import numpy as np

from cobotplan.planning.results import MovePlan

FORMAT = "cobotplan-move-plan"
VERSION = 1
MAX_ENTRY_BYTES = 1 << 29      # 512 MiB of arrays: a trajectory of hours at 1 ms, far above any real plan
_PLAN = "plan"                 # the npz member that holds the JSON (as bytes)
_SCALARS = frozenset({"float64", "float32", "int64", "int32", "bool"})


class EntryError(ValueError):
    """An entry that is not a plan of this format."""


def _name(tp: type) -> str:
    return f"{tp.__module__}.{tp.__qualname__}"


def _forward_names() -> dict[str, type]:
    """Types the plan's modules name only under TYPE_CHECKING (to keep their imports light)."""
    from cobotplan.arm.checks import ArmReport

    return {"ArmReport": ArmReport}


@lru_cache(maxsize=1)
def _schema() -> dict[str, tuple[type, dict[str, typing.Any]]]:
    """Every data type (dataclass or enum) MovePlan's fields reach, with its fields' annotations."""
    found: dict[str, tuple[type, dict[str, typing.Any]]] = {}
    extra = _forward_names()

    def reach(tp) -> None:
        for arg in typing.get_args(tp):
            reach(arg)
        if not isinstance(tp, type) or _name(tp) in found:
            return
        if issubclass(tp, enum.Enum):
            found[_name(tp)] = (tp, {})
        elif dataclasses.is_dataclass(tp):
            hints = typing.get_type_hints(tp, localns=extra)
            fields = {f.name: hints[f.name] for f in dataclasses.fields(tp)}
            found[_name(tp)] = (tp, fields)
            for ann in fields.values():
                reach(ann)

    reach(MovePlan)
    return found


# -- writing ------------------------------------------------------------------------------------------

def _encode(value, arrays: dict[str, np.ndarray]):
    if isinstance(value, enum.Enum):   # before str and int: a plan's enums are str enums
        return {"$enum": _name(type(value)), "v": value.value}
    if value is None or isinstance(value, (bool, str)) or type(value) in (int, float):
        return value
    if isinstance(value, np.generic):
        if value.dtype.name not in _SCALARS:
            raise EntryError(f"a numpy {value.dtype.name} scalar is not part of a plan")
        return {"$np": value.dtype.name, "v": value.item()}
    if isinstance(value, np.ndarray):
        if value.dtype.hasobject:
            raise EntryError("an array of objects is not part of a plan")
        name = f"a{len(arrays)}"
        arrays[name] = value
        return {"$array": name}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        if _name(type(value)) not in _schema():
            raise EntryError(f"{_name(type(value))} is not part of a plan")
        return {"$type": _name(type(value)),
                "f": {f.name: _encode(getattr(value, f.name), arrays) for f in dataclasses.fields(value)}}
    if isinstance(value, tuple):
        return {"$tuple": [_encode(v, arrays) for v in value]}
    if isinstance(value, list):
        return [_encode(v, arrays) for v in value]
    if isinstance(value, dict):
        return {"$dict": [[_encode(k, arrays), _encode(v, arrays)] for k, v in value.items()]}
    raise EntryError(f"a {type(value).__name__} is not part of a plan")


def dumps(plan: MovePlan, header: dict) -> bytes:
    """The plan as npz bytes, with header (plain JSON data) stored beside it."""
    arrays: dict[str, np.ndarray] = {}
    tree = _encode(plan, arrays)
    text = json.dumps({"format": FORMAT, "version": VERSION, "header": header, "plan": tree})
    buf = io.BytesIO()
    np.savez(buf, **{_PLAN: np.frombuffer(text.encode(), dtype=np.uint8)}, **arrays)
    return buf.getvalue()


# -- reading ------------------------------------------------------------------------------------------

def _fits(value, ann) -> bool:
    """Does value match the annotation (the subset of typing the plan's types use)?"""
    if ann is typing.Any:
        return True
    origin, args = typing.get_origin(ann), typing.get_args(ann)
    if origin in (typing.Union, types.UnionType):
        return any(_fits(value, a) for a in args)
    if ann is type(None):
        return value is None
    if origin is tuple:
        if not isinstance(value, tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_fits(v, args[0]) for v in value)
        return len(args) == len(value) and all(_fits(v, a) for v, a in zip(value, args))
    if origin is list:
        return isinstance(value, list) and (not args or all(_fits(v, args[0]) for v in value))
    if origin is dict:
        return isinstance(value, dict) and (not args or all(_fits(k, args[0]) and _fits(v, args[1])
                                                            for k, v in value.items()))
    if ann is float:
        return isinstance(value, (float, int, np.floating, np.integer)) and not isinstance(value, (bool, np.bool_))
    if ann is int:
        return isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    if ann is bool:
        return isinstance(value, (bool, np.bool_))
    if isinstance(ann, type):
        return isinstance(value, ann)
    return False   # an annotation this reader does not know: refuse rather than trust


def _decode(node, arrays):
    if node is None or isinstance(node, (bool, str, int, float)):
        return node
    if isinstance(node, list):
        return [_decode(v, arrays) for v in node]
    if not isinstance(node, dict) or len(node) not in (1, 2):
        raise EntryError("a node that is not part of a plan")
    if "$array" in node:
        name = node["$array"]
        if not isinstance(name, str) or name not in arrays:
            raise EntryError(f"no array {name!r}")
        return arrays[name]
    if "$np" in node:
        if node["$np"] not in _SCALARS or not isinstance(node.get("v"), (bool, int, float)):
            raise EntryError(f"a numpy scalar {node['$np']!r} is not part of a plan")
        return np.dtype(node["$np"]).type(node["v"])
    if "$tuple" in node and isinstance(node["$tuple"], list):
        return tuple(_decode(v, arrays) for v in node["$tuple"])
    if "$dict" in node and isinstance(node["$dict"], list):
        if not all(isinstance(kv, list) and len(kv) == 2 for kv in node["$dict"]):
            raise EntryError("a dict entry that is not a pair")
        return {_decode(k, arrays): _decode(v, arrays) for k, v in node["$dict"]}
    if "$enum" in node:
        tp, _ = _schema().get(node["$enum"], (None, None))
        if tp is None or not issubclass(tp, enum.Enum):
            raise EntryError(f"{node['$enum']!r} is not part of a plan")
        return tp(node.get("v"))
    if "$type" in node and isinstance(node.get("f"), dict):
        tp, fields = _schema().get(node["$type"], (None, None))
        if tp is None or issubclass(tp, enum.Enum) or set(node["f"]) != set(fields):
            raise EntryError(f"{node['$type']!r} with fields {sorted(node['f'])} is not part of a plan")
        values = {k: _decode(v, arrays) for k, v in node["f"].items()}
        for k, v in values.items():
            if not _fits(v, fields[k]):
                raise EntryError(f"{node['$type']}.{k} is a {type(v).__name__}, not {fields[k]}")
        return tp(**values)
    raise EntryError("a node that is not part of a plan")


def _check_sizes(data: bytes) -> None:
    """Refuse an entry whose arrays would be larger than MAX_ENTRY_BYTES, from their headers alone
    (numpy allocates an array's declared size before it reads it)."""
    total = 0
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        for info in zf.infolist():
            with zf.open(info) as fh:
                major, _ = np.lib.format.read_magic(fh)
                read = np.lib.format.read_array_header_1_0 if major == 1 else np.lib.format.read_array_header_2_0
                shape, _, dtype = read(fh)
            total += int(np.prod(shape, dtype=object)) * dtype.itemsize
            if total > MAX_ENTRY_BYTES:
                raise EntryError(f"more than {MAX_ENTRY_BYTES} bytes of arrays")


def loads(data: bytes) -> tuple[dict, MovePlan]:
    """(header, plan) from npz bytes; EntryError for anything that is not an entry of this format."""
    try:
        _check_sizes(data)
        with np.load(io.BytesIO(data), allow_pickle=False) as npz:
            arrays = {k: npz[k] for k in npz.files}
        doc = json.loads(arrays.pop(_PLAN).tobytes().decode())
        if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != VERSION:
            raise EntryError("not a move plan of this version")
        if any(a.dtype.hasobject for a in arrays.values()) or not isinstance(doc.get("header"), dict):
            raise EntryError("a malformed entry")
        plan = _decode(doc.get("plan"), arrays)
    except EntryError:
        raise
    except (ValueError, KeyError, TypeError, OSError, zipfile.BadZipFile, RecursionError, UnicodeDecodeError,
            EOFError, MemoryError) as exc:
        raise EntryError(f"unreadable: {exc}") from None
    if not isinstance(plan, MovePlan):
        raise EntryError("not a move plan")
    return doc["header"], plan
