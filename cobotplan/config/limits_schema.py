"""The limits block (shared by `profile --limits` and the cell config)."""
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from cobotplan.config.types import Number
from cobotplan.profile.limits import Limits

_PAPER = Limits()


# Ranges no collaborative robot comes near the ends of: they keep typos (1e30, 1e-30) out of the core.
V_RANGE, A_RANGE, J_RANGE, CHORD_RANGE = (1e-6, 100.0), (1e-6, 1e4), (1e-6, 1e7), (1e-9, 1.0)
# The setpoint checker judges third differences of positions: below 0.1 ms float noise swamps them at
# a stride the checker can afford, and above 20 ms the chord of one period is no longer a small arc.
DT_RANGE = (1e-4, 0.02)


class LimitsConfig(BaseModel):
    """Tool limits, SI units. Omitted keys take the paper's values."""

    model_config = ConfigDict(extra="forbid")

    v_max: Number = Field(_PAPER.v_max, ge=V_RANGE[0], le=V_RANGE[1], description="tangential speed limit [m/s]")
    a_max: Number = Field(_PAPER.a_max, ge=A_RANGE[0], le=A_RANGE[1],
                         description="tangential and centripetal acceleration limit [m/s^2]")
    j_max: Number = Field(_PAPER.j_max, ge=J_RANGE[0], le=J_RANGE[1],
                         description="tangential and centripetal jerk limit [m/s^3]")
    chord_error: Number = Field(_PAPER.chord_error, ge=CHORD_RANGE[0], le=CHORD_RANGE[1],
                               description="largest path deviation of a setpoint chord [m]")
    dt: Number = Field(_PAPER.dt, ge=DT_RANGE[0], le=DT_RANGE[1], description="interpolation period [s]")

    def to_limits(self) -> Limits:
        return Limits(**self.model_dump())

    @classmethod
    def resolve(cls, limits_file: Path | None = None, **flags: float | None) -> Limits:
        """The limits of a file (or the paper's), with the flags that are given on top."""
        from cobotplan.config.loading import load_yaml, validate

        base = validate(cls, load_yaml(limits_file), str(limits_file)) if limits_file else cls()
        merged = base.model_dump() | {k: v for k, v in flags.items() if v is not None}
        return validate(cls, merged, "limits").to_limits()


class LimitsOverride(BaseModel):
    """Per-move overrides of the shared limits; omitted keys inherit."""

    model_config = ConfigDict(extra="forbid")

    v_max: Number | None = Field(None, ge=V_RANGE[0], le=V_RANGE[1], description="[m/s]")
    a_max: Number | None = Field(None, ge=A_RANGE[0], le=A_RANGE[1], description="[m/s^2]")
    j_max: Number | None = Field(None, ge=J_RANGE[0], le=J_RANGE[1], description="[m/s^3]")
    chord_error: Number | None = Field(None, ge=CHORD_RANGE[0], le=CHORD_RANGE[1], description="[m]")
    dt: Number | None = Field(None, ge=DT_RANGE[0], le=DT_RANGE[1], description="[s]")
