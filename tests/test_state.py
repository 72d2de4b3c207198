"""Controller state: bumpless reset, snapshot/restore/pickle, gain changes, threads."""

from __future__ import annotations

import pickle
import threading

import numpy as np
import pytest

from mecanum_adrc import Controller, Disturbance, Gains, PaperPlant, ShapeError

DT = 1e-3


def settled(observer="implicit"):
    """A controller holding the origin against 5 N on x, and its plant."""
    c = Controller(dt=DT, observer=observer)
    p = PaperPlant(dt=DT, disturbance=Disturbance.constant([5.0, 0.0, 0.0]))
    p.reset([0.0, 0.0, 0.0])
    for _ in range(10000):
        p.advance(c.step(p.pose, [0.0, 0.0, 0.0]))
    return c, p


def test_reset_is_bumpless_and_full_reset_is_not():
    c, p = settled()
    before = c.step(p.pose, [0.0, 0.0, 0.0])
    p.advance(before)
    c.reset(p.pose)  # bumpless: disturbance estimate kept
    np.testing.assert_allclose(c.disturbance, [5.0, 0.0, 0.0], rtol=1e-6)
    after = c.step(p.pose, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(after, before, atol=1e-6)
    c.reset(p.pose, full=True)
    np.testing.assert_array_equal(c.disturbance, 0.0)
    jumped = c.step(p.pose, [0.0, 0.0, 0.0])
    assert abs(jumped[0] - before[0]) > 4.0  # loses the 5 N compensation at once


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
def test_snapshot_restore_and_pickle_continue_bit_identically(observer):
    c, p = settled(observer)
    snap = c.snapshot()
    twin = Controller.from_state(snap)
    pickled = pickle.loads(pickle.dumps(c))
    other = Controller()
    other.restore(snap)
    rng = np.random.default_rng(0)
    for _ in range(500):
        y = p.pose + rng.normal(0, 1e-6, 3)
        ref = rng.normal(0, 0.01, 3)
        outs = [ctrl.step(y, ref) for ctrl in (c, twin, pickled, other)]
        for o in outs[1:]:
            np.testing.assert_array_equal(o, outs[0])
        p.advance(outs[0])
    np.testing.assert_array_equal(twin.snapshot(), c.snapshot())


def test_snapshot_keeps_options_policy_and_fault_counters():
    c = Controller(dt=5e-4, observer="explicit", rejection=False, strict=False, innovation_gate=0.2)
    c.step(None, [0, 0, 0])
    d = Controller.from_state(c.snapshot())
    assert (d.dt, d.observer, d.rejection, d.innovation_gate) == (5e-4, "explicit", False, 0.2)
    assert d.fault_count == 1 and d.held_steps == 1


def test_restore_rejects_garbage():
    with pytest.raises(ShapeError, match="state"):
        Controller.from_state(np.zeros(5))
    bad = Controller().snapshot()
    bad[1] = -4.7  # a negative mass
    with pytest.raises(ValueError, match="mass"):
        Controller.from_state(bad)


def test_gain_change_keeps_the_estimate_and_changes_only_the_feedback():
    c, p = settled()
    c.step(p.pose + np.array([0.001, 0, 0]), [0, 0, 0])  # a 1 mm error to see the gains act
    gh = c.disturbance.copy()
    x2 = c.x2_hat.copy()
    old = c.gains
    new = Gains.from_bandwidth(wn=8.0, zeta=0.9, c3=4.0, cutoff=(30.0, 30.0, 30.0))
    c.set_gains(new)
    np.testing.assert_allclose(c.disturbance, gh, rtol=1e-12)  # no jump in the estimate
    np.testing.assert_array_equal(c.x2_hat, x2)
    y = p.pose + np.array([0.001, 0, 0])
    tau = c.step(y, [0, 0, 0])
    # The new law, from the math: tau = mu x2 + M (-K1 e1 - K2 e2) - Gamma_hat, with the new
    # gains and the (continuous) estimates of this step.
    m, mu = c.robot.inertia, c.robot.friction
    expected = mu * c.x2_hat + m * (-new.k1 * y - new.k2 * c.x2_hat) - c.disturbance
    np.testing.assert_allclose(tau, expected, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(c.disturbance, gh, rtol=0.01)
    assert not np.array_equal(new.k1, old.k1)


def test_gain_change_rejects_a_cutoff_above_nyquist_and_keeps_the_old_gains():
    c = Controller(dt=DT)
    with pytest.raises(ValueError, match="cutoff"):
        c.set_gains(Gains(cutoff=5000.0))
    assert c.gains == Gains()


def test_shared_between_threads_does_not_crash():
    """Documented: not thread-safe for concurrent stepping. The GIL serializes step(); the
    calls complete, and a concurrent step during step_batch (which releases the GIL) raises
    RuntimeError instead of racing."""
    c = Controller()
    errors = []

    def hammer():
        try:
            for _ in range(2000):
                c.step([0.0, 0.0, 0.0], [0.01, 0.0, 0.0])
        except RuntimeError as exc:  # already borrowed during a step_batch
            errors.append(exc)

    def batch():
        try:
            c.step_batch(np.zeros((20000, 3)), np.zeros((20000, 3)))
        except RuntimeError as exc:
            errors.append(exc)

    threads = [threading.Thread(target=hammer) for _ in range(3)] + [threading.Thread(target=batch)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.all(np.isfinite(np.r_[c.x1_hat, c.x2_hat, c.disturbance, c.last_force]))
    assert all("borrow" in str(e).lower() for e in errors)
