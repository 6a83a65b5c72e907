"""The cell file's reference page, generated from the pydantic models: `python -m cobotplan.config.schema_doc`.

docs/cell-schema.md is this module's output (`make docs` writes it; a test holds the committed page to it),
so the page can never drift from what the loader accepts.
"""
import typing
from types import NoneType, UnionType

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

HEADER = """# The cell file

Generated from the pydantic models (`cobotplan/config/`) by `make docs`; do not edit by hand.
Every length is in metres, every time in seconds, every angle in radians. Unknown keys are refused,
and numbers are strict (`true` is not 1, `"1"` is not 1). Names are identifiers: {name_rule}.
"""


def _type_name(annotation) -> str:
    """A field's type in words: a model's name, a list of, one of, a number..."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _type_name(typing.get_args(annotation)[0])
    if origin in (typing.Union, UnionType):
        args = [a for a in typing.get_args(annotation) if a is not NoneType]
        names = " or ".join(_type_name(a) for a in args)
        return f"{names} (optional)" if len(args) < len(typing.get_args(annotation)) else names
    if origin is typing.Literal:
        return " or ".join(f"`{v}`" for v in typing.get_args(annotation))
    if origin in (list, tuple):
        args = [a for a in typing.get_args(annotation) if a is not Ellipsis]
        if origin is tuple and len(args) > 1 and len(set(map(str, args))) == 1:
            return f"[{len(args)} x {_type_name(args[0])}]"
        inner = ", ".join(_type_name(a) for a in args)
        return f"list of {inner}"
    if origin is dict:
        key, value = typing.get_args(annotation)
        return f"map of {_type_name(key)} to {_type_name(value)}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return f"[{annotation.__name__}](#{annotation.__name__.lower()})"
    return {float: "number", int: "integer", str: "name", bool: "true or false"}.get(annotation, str(annotation))


def _default(field) -> str:
    if field.is_required():
        return "required"
    if field.default_factory is not None:
        model = field.default_factory
        return "its defaults" if isinstance(model, type) and issubclass(model, BaseModel) else "empty"
    if field.default is PydanticUndefined or field.default is None:
        return "none"
    return f"`{field.default}`"


def _models(root: type[BaseModel]) -> list[type[BaseModel]]:
    """root and every model its fields name, in the order a reader meets them."""
    found, todo = [], [root]
    while todo:
        model = todo.pop(0)
        if model in found:
            continue
        found.append(model)
        for field in model.model_fields.values():
            todo += [t for t in _nested(field.annotation) if t not in found]
    return found


def _nested(annotation) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for a in typing.get_args(annotation) for m in _nested(a)]


def schema_page() -> str:
    from cobotplan.config.cell_schema import CellConfig
    from cobotplan.config.types import NAME_RULE

    lines = [HEADER.format(name_rule=NAME_RULE)]
    for model in _models(CellConfig):
        lines += [f"## {model.__name__}", ""]
        doc = (model.__doc__ or "").strip()
        if doc and not doc.startswith("A base class"):
            lines += [" ".join(doc.split()), ""]
        lines += ["| key | type | default | meaning |", "|---|---|---|---|"]
        for name, field in model.model_fields.items():
            meaning = (field.description or "").replace("|", "\\|")
            lines.append(f"| `{name}` | {_type_name(field.annotation)} | {_default(field)} | {meaning} |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":
    print(schema_page(), end="")
