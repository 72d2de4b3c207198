"""Status flags of ``Controller.step`` (see docs/reliability.md).

The values come from the Rust core, so the two cannot drift apart.
"""

from __future__ import annotations

import enum

from . import _core

__all__ = ["Status"]


class Status(enum.IntFlag):
    """Flags of the last :meth:`Controller.step`; ``Status(ctrl.status)`` decodes them.

    - ``MEASUREMENT_INVALID``: the measurement was None, NaN or infinite; the last output was
      held and the observer and filter were left untouched.
    - ``INNOVATION_GATED``: the measurement was further from the prediction than the
      innovation gate; held like an invalid one.
    - ``DT_CLAMPED``: the sample interval was outside [dt_min, dt_max] and was clamped.
    - ``RECOVERING``: the step follows at least one held step.
    - ``DIVERGED``: the state became non-finite; the last finite output is held until a reset
      (``reset(y0)`` then starts afresh at ``y0``). Sticky.

    ``str()`` names the set flags, lowest bit first: ``str(Status(5))`` is
    ``"MEASUREMENT_INVALID|DT_CLAMPED"``, ``str(Status(0))`` is ``"OK"``; bits without a name
    (none today) appear as a hexadecimal remainder.
    """

    OK = 0
    MEASUREMENT_INVALID = _core.STATUS_MEASUREMENT_INVALID
    INNOVATION_GATED = _core.STATUS_INNOVATION_GATED
    DT_CLAMPED = _core.STATUS_DT_CLAMPED
    RECOVERING = _core.STATUS_RECOVERING
    DIVERGED = _core.STATUS_DIVERGED

    def __str__(self) -> str:
        value = int(self)
        if value == 0:
            return "OK"
        names = []
        for flag in _FLAGS:
            if value & flag.value:
                names.append(str(flag.name))
                value &= ~flag.value
        if value:
            names.append(hex(value))
        return "|".join(names)

    def __format__(self, spec: str) -> str:
        return str(self) if spec == "" else format(int(self), spec)


_FLAGS = sorted((f for f in Status if f.value), key=lambda f: f.value)
