"""The call forms of Controller.step agree with each other, and copies are independent."""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

from mecanum_adrc import Controller, InvalidTypeError, ShapeError


def stream(n=500, seed=3):
    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.normal(0, 1e-4, (n, 3)), axis=0)
    p = np.tile([-0.1, 0.1, 0.05], (n, 1))
    v = rng.normal(0, 0.01, (n, 3))
    a = rng.normal(0, 0.1, (n, 3))
    return y, p, v, a


@pytest.mark.parametrize("observer", ["implicit", "explicit"])
def test_step_into_and_step_batch_equal_step(observer):
    y, p, v, a = stream()
    one, into, batch = (Controller(observer=observer) for _ in range(3))
    out = np.empty(3)
    expected = []
    for k in range(len(y)):
        expected.append(one.step(y[k], p[k], v[k], a[k]))
        into.step_into(out, y[k], p[k], v[k], a[k])
        np.testing.assert_array_equal(out, expected[-1])
    np.testing.assert_array_equal(batch.step_batch(y, p, v, a), np.array(expected))
    np.testing.assert_array_equal(batch.x2_hat, one.x2_hat)


def test_defaults_of_vel_and_acc_are_zero():
    y, p, _, _ = stream(50)
    a, b = Controller(), Controller()
    z = np.zeros(3)
    for k in range(50):
        np.testing.assert_array_equal(a.step(y[k], p[k]), b.step(y[k], p[k], z, z))


def test_lists_tuples_int_and_strided_inputs_are_accepted():
    c = Controller()
    ref = np.zeros((3, 2))[:, 0]  # a non-contiguous view
    ints = np.zeros(3, dtype=np.int64)
    np.testing.assert_array_equal(c.step([0, 0, 0], (0.0, 0.0, 0.0)), c.step(ints, ref))


def _layouts(v: np.ndarray) -> dict[str, object]:
    """The same three values in every memory layout the fast reader must handle or refuse."""
    buf = np.zeros(3 * 8 + 1, dtype=np.uint8)
    unaligned = np.frombuffer(buf.data, dtype=np.float64, count=3, offset=1)
    unaligned[:] = v
    wide = np.zeros(9)
    wide[::3] = v
    return {
        "contiguous": v.copy(),
        "reversed view": v[::-1].copy()[::-1],
        "strided view": wide[::3],
        "unaligned": unaligned,
        "big-endian": v.astype(">f8"),
        "float32": v.astype(np.float32),  # exact for these dyadic values
        "matrix row": np.asarray(np.atleast_2d(v))[0],
        "tuple of floats": tuple(v.tolist()),
        "list of floats": v.tolist(),
        "tuple of numpy floats": tuple(np.float64(x) for x in v),
    }


@pytest.mark.parametrize("layout", list(_layouts(np.zeros(3))))
def test_every_input_layout_reads_the_same_values(layout: str) -> None:
    y = np.array([0.015625, -0.25, 0.5])
    p = np.array([-0.5, 0.75, -0.125])
    a, b = Controller(), Controller()
    for _ in range(3):
        want = a.step(y, p, p, y)
        got = b.step(
            _layouts(y)[layout], _layouts(p)[layout], _layouts(p)[layout], _layouts(y)[layout]
        )
        np.testing.assert_array_equal(got, want)


def test_step_into_rejects_bad_outputs():
    c = Controller()
    with pytest.raises(ShapeError, match="out"):
        c.step_into(np.empty(4), [0, 0, 0], [0, 0, 0])
    with pytest.raises(InvalidTypeError, match="out"):
        c.step_into(np.empty(3, dtype=np.float32), [0, 0, 0], [0, 0, 0])
    ro = np.empty(3)
    ro.setflags(write=False)
    with pytest.raises(InvalidTypeError, match="out"):
        c.step_into(ro, [0, 0, 0], [0, 0, 0])


def test_step_batch_rejects_mismatched_lengths():
    with pytest.raises(ShapeError, match="pos_ref"):
        Controller().step_batch(np.zeros((5, 3)), np.zeros((4, 3)))


def test_copy_is_independent():
    c = Controller()
    c.step([0.01, 0, 0], [0, 0, 0])
    d = copy.copy(c)
    np.testing.assert_array_equal(d.x1_hat, c.x1_hat)
    d.step([0.5, 0, 0], [0, 0, 0])
    assert not np.array_equal(d.x1_hat, c.x1_hat)


def test_many_controllers_at_any_address_step_and_copy() -> None:
    """Controllers live in objects Python allocates (16-byte alignment); each must step, copy and
    pickle wherever it lands, with the same results as the first one."""
    y, p = np.array([0.01, -0.02, 0.003]), np.array([0.1, -0.1, 0.0])
    first = Controller()
    want = [first.step(y * k, p) for k in range(5)]
    keep = []
    for n in range(300):
        junk = [bytearray(n % 48 + 1) for _ in range(n % 5)]  # vary the heap layout
        c = Controller()
        got = [c.step(y * k, p) for k in range(5)]
        np.testing.assert_array_equal(got, want)
        keep.extend([c, copy.copy(c), pickle.loads(pickle.dumps(c)), junk])
    for c in keep[::4]:
        c.step(y, p)
