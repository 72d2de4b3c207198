"""Hypothesis strategies shared by the tests of the NumPy reference and of its agreement with the
Rust core."""

from __future__ import annotations

from hypothesis import strategies as st


def finite(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Finite floats in ``[lo, hi]``."""
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


#: Physical robots: mass (kg), wheel radius, d1, d2 (m), inertias (kg m^2), viscous friction
#: (N s/m, N s/m, N m s/rad), as the keyword arguments of ``Robot``.
robots = st.fixed_dictionaries(
    {
        "mass": finite(1.0, 50.0),
        "wheel_radius": finite(0.02, 0.2),
        "d1": finite(0.05, 0.5),
        "d2": finite(0.05, 0.5),
        "platform_inertia": finite(0.01, 5.0),
        "wheel_inertia": finite(1e-6, 1e-3),
        "friction": st.tuples(finite(0.0, 10.0), finite(0.0, 10.0), finite(0.0, 1.0)),
    }
)
