"""Defects at the seams between calls, threads and memory (docs/reliability.md, "Seams").

Each test fails on the code before the fix: a ``PanicException`` (a ``BaseException``) from a
borrowed controller, an aborted interpreter on a failed allocation, undefined behaviour on
unaligned foreign memory.
"""

from __future__ import annotations

import copy
import pickle
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

from mecanum_adrc import Controller, PaperPlant, simulate
from mecanum_adrc.exceptions import BusyError, InvalidTypeError, MecanumAdrcError

Z = np.zeros(3)


def _busy_controller() -> tuple[Controller, threading.Thread]:
    """A controller inside a long ``step_batch`` in another thread (GIL released)."""
    c = Controller()
    y = np.zeros((3_000_000, 3))
    th = threading.Thread(target=c.step_batch, args=(y, y))
    th.start()
    time.sleep(0.05)
    return c, th


@pytest.mark.parametrize(
    "use",
    [
        pytest.param(lambda c: pickle.dumps(c), id="pickle"),
        pytest.param(lambda c: copy.deepcopy(c), id="deepcopy"),
        pytest.param(lambda c: copy.copy(c), id="copy"),
        pytest.param(lambda c: c.step(Z, Z), id="step"),
        pytest.param(
            lambda c: simulate(c, PaperPlant(), np.zeros((5, 3)), np.zeros((5, 3))), id="simulate"
        ),
    ],
)
def test_a_controller_in_use_gives_a_runtime_error_not_a_panic(use) -> None:
    c, th = _busy_controller()
    try:
        if not th.is_alive():
            pytest.skip("the batch finished before the probe (machine too fast)")
        with pytest.raises(RuntimeError) as info:
            use(c)
        assert isinstance(info.value, (BusyError, RuntimeError))
    finally:
        th.join()
    # afterwards it works again
    pickle.loads(pickle.dumps(c)).step(Z, Z)


def test_a_callback_that_pickles_the_controller_mid_call() -> None:
    c = Controller()

    class Sneaky:
        def __float__(self) -> float:
            pickle.dumps(c)
            return 0.0

    with pytest.raises(BusyError):
        c.step([Sneaky(), 0.0, 0.0], Z)
    assert np.all(np.isfinite(c.step(Z, Z)))


def _unaligned(shape: tuple[int, ...]) -> np.ndarray:
    n = int(np.prod(shape))
    buf = bytearray(8 * n + 1)
    return np.ndarray(shape, np.float64, buf, 1)


def test_unaligned_out_is_refused_without_stepping() -> None:
    c = Controller()
    out = _unaligned((3,))
    assert out.ctypes.data % 8 != 0
    before = c.snapshot()
    with pytest.raises(InvalidTypeError, match="out"):
        c.step_into(out, Z, [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(c.snapshot(), before)


def test_unaligned_inputs_give_the_aligned_result() -> None:
    rng = np.random.default_rng(3)
    y = rng.normal(scale=1e-3, size=(50, 3))
    p = rng.normal(scale=1e-2, size=(50, 3))
    uy, up = _unaligned(y.shape), _unaligned(p.shape)
    uy[...] = y
    up[...] = p
    a, b = Controller(), Controller()
    np.testing.assert_array_equal(a.step_batch(uy, up), b.step_batch(y, p))
    one = _unaligned((3,))
    one[...] = p[0]
    np.testing.assert_array_equal(Controller().step(one, one), Controller().step(p[0], p[0]))


def test_failed_allocation_is_a_memory_error_not_an_abort() -> None:
    """Under a 4 GiB address-space limit a 60e6-row batch cannot be copied: MemoryError."""
    code = textwrap.dedent(
        """
        import resource, sys
        import numpy as np
        from mecanum_adrc import Controller
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
        z = np.broadcast_to(np.zeros(3), (60_000_000, 3))
        try:
            Controller().step_batch(z, z)
        except MemoryError as e:
            print("MemoryError", type(e).__name__)
            sys.exit(0)
        sys.exit(3)
        """
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr[-2000:])
    assert "MemoryError" in r.stdout


def test_busy_error_is_in_the_hierarchy() -> None:
    assert issubclass(BusyError, MecanumAdrcError)
    assert issubclass(BusyError, RuntimeError)


#: Index of the velocity estimate x2 in a snapshot (layout version 3: version, 9 robot, 18 gain,
#: 3 option and 4 policy values, then x1, x2, ...; crates/adrc-core/src/control/snapshot.rs).
X2 = slice(1 + 9 + 18 + 3 + 4 + 3, 1 + 9 + 18 + 3 + 4 + 6)


def test_a_diverging_state_is_held_and_flagged_never_returned() -> None:
    """A restored state near the top of the float range overflows in the first step: the output
    stays finite (the last finite one is held), DIVERGED is set and sticky, and a reset starts
    afresh."""
    from mecanum_adrc import Status

    snap = Controller().snapshot()
    snap[X2] = 1.5e308
    c = Controller.from_state(snap)
    target = [0.1, -0.1, 0.05]
    for k in range(50):
        tau = c.step(Z, target)
        assert np.all(np.isfinite(tau)), k
        assert c.status & Status.DIVERGED, k
    np.testing.assert_array_equal(tau, c.last_force)
    d = pickle.loads(pickle.dumps(c))  # the flag round-trips
    assert d.status & Status.DIVERGED
    c.reset([0.0, 0.0, 0.0])
    assert c.status == 0
    tau = c.step(Z, target)
    assert np.all(np.isfinite(tau)) and c.status == 0


def test_gains_outside_the_discrete_stability_region_are_refused() -> None:
    """The reproducer of the issue (wn = 1500 rad/s at 1 ms) is refused with the limit named,
    at construction, in set_gains and in restore."""
    from mecanum_adrc import Gains, InvalidParameterError

    bad = Gains.from_bandwidth(wn=1500.0)
    with pytest.raises(InvalidParameterError, match="unstable at dt = 0.001 s"):
        Controller(gains=bad)
    with pytest.raises(InvalidParameterError, match=r"largest stable K2 on x is (1999|2000)\.\d"):
        Controller(gains=Gains(k2=2500.0))
    c = Controller()
    with pytest.raises(InvalidParameterError, match="unstable at dt"):
        c.set_gains(bad)
    assert c.gains == Gains()
    snap = c.snapshot()
    snap[1 + 9 + 15 : 1 + 9 + 18] = 1e9  # k2
    with pytest.raises(InvalidParameterError, match="unstable at dt"):
        Controller.from_state(snap)


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
def test_both_sides_of_the_k2_boundary(observer: str) -> None:
    """K2 dt = 2 is where the saturated regime's loop `x2 <- (1 - K2 dt) x2 + ...` turns
    unstable (docs/model.md section 10). The issue's reproducer (a step towards a target with
    the measurement held at 0): just inside, the force stays at the size of the first feedback
    kick M K1 |e|; outside, the controller is refused, and the NumPy reference of the same
    equations (tests/reference.py, which accepts any gains) diverges."""
    import reference

    from mecanum_adrc import Gains, InvalidParameterError, Robot

    target = [0.1, -0.1, 0.05]
    kick = float(np.max(Robot().inertia * Gains().k1 * np.abs(target)))  # M K1 |e|, N
    limit = 2.0 / 1e-3
    c = Controller(gains=Gains(k2=0.995 * limit), observer=observer)
    c.reset([0.0, 0.0, 0.0])
    peak = max(np.abs(c.step(Z, target)).max() for _ in range(3000))
    assert peak <= 2.0 * kick
    with pytest.raises(InvalidParameterError, match="unstable at dt"):
        Controller(gains=Gains(k2=1.005 * limit), observer=observer)
    ref = reference.ReferenceController(None, {"k2": [1.15 * limit] * 3}, 1e-3, observer=observer)
    ref.reset([0.0, 0.0, 0.0])
    with np.errstate(all="ignore"):
        taus = [ref.step([0.0, 0.0, 0.0], target, Z, Z) for _ in range(3000)]
    assert not np.all(np.isfinite(taus[-1])) or np.abs(taus[-1]).max() > 1e6 * kick


def test_every_state_a_running_controller_reaches_round_trips() -> None:
    """High gains and a far reference drive the last force beyond 1e12 N: it still pickles."""
    from mecanum_adrc import Gains

    c = Controller(gains=Gains(k1=1e4, k2=200.0))
    c.step([0.0, 0.0, 0.0], [1e9, 0.0, 0.0])
    assert np.abs(c.last_force).max() > 1e12
    d = pickle.loads(pickle.dumps(c))
    np.testing.assert_array_equal(d.snapshot(), c.snapshot())
    np.testing.assert_array_equal(d.step(Z, Z), c.step(Z, Z))


def test_reset_and_applied_force_have_the_bounds_of_step() -> None:
    from mecanum_adrc import InvalidParameterError

    c = Controller()
    with pytest.raises(InvalidParameterError, match="v0"):
        c.reset([0.0, 0.0, 0.0], [1e308] * 3)
    with pytest.raises(InvalidParameterError, match="y0"):
        c.reset([2e9, 0.0, 0.0])
    with pytest.raises(InvalidParameterError, match="tau"):
        c.set_applied_force([1e308] * 3)
    assert np.all(np.isfinite(c.step(Z, Z)))
    pickle.loads(pickle.dumps(c))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: __import__("mecanum_adrc").Motor(gear_ratio=1e308), "gear_ratio"),
        (lambda: __import__("mecanum_adrc").Motor().no_load_wheel_rate(1e308), "voltage"),
        (lambda: __import__("mecanum_adrc").Motor().wheel_torque(12.0, 1e308), "wheel_rate"),
        (lambda: __import__("mecanum_adrc").WheeledPlant(battery_voltage=1e308), "battery_voltage"),
        (lambda: __import__("mecanum_adrc").Sensors(tracker_noise=1e308), "tracker_noise"),
        (lambda: __import__("mecanum_adrc").Kinematics().wheel_rates([1e308] * 3), "body_twist"),
        (
            lambda: __import__("mecanum_adrc").Kinematics().generalized_force([1e308] * 4),
            "wheel_torques",
        ),
        (
            lambda: simulate(
                Controller(),
                PaperPlant(),
                np.full((3, 3), 1e308),
                np.zeros((3, 3)),
                np.zeros((3, 3)),
            ),
            "pos",
        ),
    ],
)
def test_extreme_finite_values_are_refused_not_turned_into_inf(call, name) -> None:
    """Issue 11 item 11: one bound policy for physical inputs (parameters within
    MAX_PARAMETER = 1e12, signals within MAX_SIGNAL = 1e9)."""
    from mecanum_adrc import InvalidParameterError

    with pytest.raises(InvalidParameterError, match=name):
        call()


def test_loose_types_of_t_and_masked_measurements_are_refused() -> None:
    """Issue 11 item 12: a complex or numpy-bool timestamp, and a masked measurement (its
    hidden entries are never read)."""
    c = Controller()
    for t in (np.complex128(1 + 5j), np.bool_(True)):
        with pytest.raises(InvalidTypeError, match="t"):
            c.step(Z, Z, t=t)
    masked = np.ma.array([0.1, 999.0, 0.3], mask=[0, 1, 0])
    with pytest.raises(InvalidTypeError, match="y"):
        c.step(masked, Z)
    with pytest.raises(InvalidTypeError, match="y"):
        c.step_batch(np.ma.array(np.zeros((4, 3)), mask=False), np.zeros((4, 3)))
    assert np.all(np.isfinite(c.step(Z, Z)))
