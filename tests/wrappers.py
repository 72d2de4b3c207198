"""Plants written around a core plant (PlantProtocol objects) for the controller tests: the
base delegates everything; a test's wrapper changes what it needs (the measurement, the
applied force)."""

from __future__ import annotations

from typing import Any

import numpy as np


class PlantWrapper:
    """Delegates the PlantProtocol members to ``inner`` (a core plant or another wrapper)."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner

    dt = property(lambda self: self.inner.dt)
    time = property(lambda self: self.inner.time)
    pose = property(lambda self: self.inner.pose)
    velocity = property(lambda self: self.inner.velocity)

    def reset(self, q0: Any, v0: Any) -> None:
        self.inner.reset(q0, v0)

    def measure(self) -> np.ndarray:
        return np.asarray(self.inner.measure(), dtype=float)

    def advance(self, tau: Any) -> np.ndarray:
        out = self.inner.advance(tau)
        return np.asarray(tau if out is None else out, dtype=float)

    def lumped_disturbance(self, tau: Any) -> np.ndarray:
        return self.inner.lumped_disturbance(tau)
