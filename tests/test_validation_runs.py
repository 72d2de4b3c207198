"""Validation of the public API, table-driven: the closed-loop runs.

``simulate``, ``montecarlo.monte_carlo`` and ``Randomization``, ``experiments.make_plant`` and
``make_profile``.

Builders and checks: ``validation_cases.py``; completeness: ``test_validation_coverage.py``.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest
from validation_cases import NAN, SHAPE, TYPE, VALUE, Case, Cases, case_ids, check

from mecanum_adrc import Controller, Disturbance, PaperPlant, Robot, Sensors, WheeledPlant, simulate
from mecanum_adrc.config import default_config
from mecanum_adrc.experiments import make_plant, make_profile
from mecanum_adrc.montecarlo import Randomization, monte_carlo

CASES = Cases()

SIM_N = 20
SIM_POS = np.zeros((SIM_N, 3))
SIM_POS[5:] = [1.0, -1.0, 0.0]
SIM_ZERO = np.zeros((SIM_N, 3))


_MC_BASE = default_config()
MC_CFG = dataclasses.replace(
    _MC_BASE, experiment=dataclasses.replace(_MC_BASE.experiment, duration=0.1, settle=0.02)
)


def _mc(**kw):
    args: dict[str, Any] = {"profile": "cubic", "trials": 2, "seed": 0, "threads": 1}
    args.update(kw)
    cfg = args.pop("config", MC_CFG)
    return monte_carlo(cfg, **args)


# simulate ---------------------------------------------------------------------------------


def _sim(controller=None, plant=None, pos=SIM_POS, vel=None, acc=None, q0=None):
    c = Controller() if controller is None else controller
    p = PaperPlant() if plant is None else plant
    return simulate(c, p, pos, vel, acc, q0=q0)


CASES.instance(
    "simulate",
    "controller",
    lambda v: simulate(v, PaperPlant(), SIM_POS),
    wrong=Robot(),
    required=True,
)
CASES.instance(
    "simulate",
    "plant",
    lambda v: simulate(Controller(), v, SIM_POS),
    wrong=Disturbance.none(),
    required=True,
)
CASES.extra(
    "simulate", "dt", lambda v: _sim(plant=PaperPlant(dt=v)), {"plant_dt_mismatch": (2e-3, VALUE)}
)
CASES.rows("simulate", "pos", lambda v: _sim(pos=v), valid=SIM_POS)
CASES.rows(
    "simulate",
    "vel",
    lambda v: _sim(vel=v),
    valid=SIM_ZERO + [1.0, 0.0, 0.0],
    required=False,
    extra={"fewer_rows": (SIM_ZERO[:-1], SHAPE)},
)
CASES.rows(
    "simulate",
    "acc",
    lambda v: _sim(acc=v),
    valid=SIM_ZERO + [0.0, 1.0, 0.0],
    required=False,
    extra={"more_rows": (np.zeros((SIM_N + 1, 3)), SHAPE)},
)
CASES.vector("simulate", "q0", lambda v: _sim(q0=v), valid=[1, 0, 0])
CASES.rows(
    "simulate",
    "pos",
    lambda v: _sim(plant=WheeledPlant(sensors=Sensors.ideal()), pos=v),
    valid=SIM_POS,
    skip=("3d", "empty", "dict", "object", "bool_array", "int_array"),
)


# montecarlo, experiments ------------------------------------------------------------------
CASES.instance("montecarlo.monte_carlo", "config", lambda v: _mc(config=v), wrong=Robot())
CASES.option("montecarlo.monte_carlo", "profile", lambda v: _mc(profile=v), required=True)
CASES.count(
    "montecarlo.monte_carlo", "trials", lambda v: _mc(trials=v), valid=2, minimum=1, required=True
)
CASES.count(
    "montecarlo.monte_carlo",
    "seed",
    lambda v: _mc(seed=v),
    valid=3,
    minimum=0,
    required=True,
    extra={"2**64": (2**64, VALUE)},
)
CASES.count("montecarlo.monte_carlo", "threads", lambda v: _mc(threads=v), valid=2, minimum=1)
CASES.count(
    "montecarlo.monte_carlo", "chunk", lambda v: _mc(chunk=v), valid=1, minimum=1, skip=("huge",)
)  # a chunk larger than the run is harmless
CASES.instance(
    "montecarlo.monte_carlo", "randomization", lambda v: _mc(randomization=v), wrong=Robot()
)
CASES.emit(
    "montecarlo.monte_carlo",
    "progress",
    lambda v: _mc(progress=v),
    {"int": (1, TYPE), "str": ("abc", TYPE)},
)
for _k in ("mass", "inertia", "friction"):
    CASES.scalar(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=Randomization(**{k: v})),
        valid=0.0,
        domain="nonneg",
        extra={"one": (1.0, VALUE)},
    )
for _k in ("disturbance", "noise"):
    CASES.emit(
        "montecarlo.Randomization",
        _k,
        lambda v, k=_k: _mc(randomization=Randomization(**{k: v})),
        {
            "nan_element": ((NAN, 0.0, 0.0), VALUE),
            "length2": ((1.0, 1.0), SHAPE),
            "negative_element": ((0.0, 0.0, -1.0), VALUE),
            "str": ("abc", TYPE),
        },
    )
CASES.option(
    "experiments.make_plant", ("kind", "plant"), lambda v: make_plant(v, MC_CFG), required=True
)
CASES.option(
    "experiments.make_profile",
    ("kind", "profile"),
    lambda v: make_profile(v, MC_CFG.experiment),
    required=True,
)


@pytest.mark.parametrize("case", CASES, ids=case_ids(CASES))
def test_invalid_input(case: Case) -> None:
    check(case)
