"""The limits block (shared by `profile --limits` and the cell config)."""
from pydantic import BaseModel, ConfigDict, Field

from cobotplan.limits import Limits

_PAPER = Limits()


class LimitsConfig(BaseModel):
    """Tool limits, SI units. Omitted keys take the paper's values."""

    model_config = ConfigDict(extra="forbid")

    v_max: float = Field(_PAPER.v_max, gt=0, allow_inf_nan=False, description="tangential speed limit [m/s]")
    a_max: float = Field(_PAPER.a_max, gt=0, allow_inf_nan=False,
                         description="tangential and centripetal acceleration limit [m/s^2]")
    j_max: float = Field(_PAPER.j_max, gt=0, allow_inf_nan=False,
                         description="tangential and centripetal jerk limit [m/s^3]")
    chord_error: float = Field(_PAPER.chord_error, gt=0, allow_inf_nan=False,
                               description="largest path deviation of a setpoint chord [m]")
    dt: float = Field(_PAPER.dt, gt=0, le=1.0, allow_inf_nan=False, description="interpolation period [s]")

    def to_limits(self) -> Limits:
        return Limits(**self.model_dump())


class LimitsOverride(BaseModel):
    """Per-move overrides of the shared limits; omitted keys inherit."""

    model_config = ConfigDict(extra="forbid")

    v_max: float | None = Field(None, gt=0, allow_inf_nan=False, description="[m/s]")
    a_max: float | None = Field(None, gt=0, allow_inf_nan=False, description="[m/s^2]")
    j_max: float | None = Field(None, gt=0, allow_inf_nan=False, description="[m/s^3]")
    chord_error: float | None = Field(None, gt=0, allow_inf_nan=False, description="[m]")
    dt: float | None = Field(None, gt=0, le=1.0, allow_inf_nan=False, description="[s]")
