"""The CasADi twin of the multi-rate window (benchmarks/peers.py) solves hvacsim's problem.

hvacsim's NL-EMPC (Pyomo, cyipopt) and ``benchmarks.peers.CasadiEMPC`` (plain CasADi,
the room input inline, its own multiplier mapping) on one scenario with
``controller.stages``: two formulations written apart, to tol 1e-8. The first window
starts a quarter past the hour (alignment 1), so six steps visit all four alignments
and warm-start across them.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("casadi")

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks.peers import CasadiEMPC, _shifted_blocks  # noqa: E402
from hvacsim.mpc.stages import Stages  # noqa: E402
from hvacsim.scenario import load_scenario  # noqa: E402
from hvacsim.simulate import ClosedLoop  # noqa: E402

SCENARIO = ROOT / "scenarios" / "paper-occupancy-1-battery.yaml"
STEPS = 6


def _run(peer: bool) -> list:
    """The decisions of a few closed-loop steps, with hvacsim's controller or the peer."""
    sc = load_scenario(
        SCENARIO,
        [
            "controller.stages={fine: 2h, coarse: 1h}",
            "time.start=2026-07-15 16:15",
            f"time.duration={15 * STEPS}min",
        ],
    )
    loop = ClosedLoop(sc)
    ctrl = loop.controller
    if peer:  # as benchmarks/scale.py's closed_loop
        loop.controller = CasadiEMPC.twin_of(ctrl)
    out = []
    while loop.k < loop.n_steps:
        out.append(loop.advance().decision)
    return out


@pytest.fixture(scope="module")
def both() -> tuple[list, list]:
    return _run(False), _run(True)


def test_the_peer_solves_the_same_staged_problem(both):
    ours, peer = both
    assert len(ours) == len(peer) == STEPS
    for a, b in zip(ours, peer, strict=True):
        assert a.status == b.status == "optimal"
    # the first window: the same data and state, so the same optimum (measured 3e-10)
    assert peer[0].objective == pytest.approx(ours[0].objective, rel=1e-7)
    for a, b in zip(ours, peer, strict=True):
        # each step's applied control (measured: flows 3e-10 kg/s, battery 3e-9 kW)
        np.testing.assert_allclose(b.control.flow_kg_s, a.control.flow_kg_s, rtol=0, atol=1e-6)
        assert b.control.battery_power_kw == pytest.approx(a.control.battery_power_kw, abs=1e-6)
        assert b.objective == pytest.approx(a.objective, rel=1e-7)
        # the plans brought back to the plant's steps
        np.testing.assert_allclose(b.plan.temps_c, a.plan.temps_c, rtol=0, atol=1e-5)


def test_the_peer_warm_starts_across_alignments_as_hvacsim_does(both):
    ours, peer = both
    # measured: hvacsim 5, 5, 6, 7, 7 and the peer 5, 5, 7, 7, 6 warm iterations; with the
    # multipliers mapped without the one-step shift the peer takes 11-16
    for a, b in zip(ours[1:], peer[1:], strict=True):
        assert abs(b.iterations - a.iterations) <= 2, (a.iterations, b.iterations)


def test_the_time_map_of_the_multipliers():
    """Stages of 8 fine steps then 4, W = 16, from alignment 0 to alignment 1.

    Old window: 8 one-step stages, then stages starting at steps 8 and 12. New window
    (one step later): 11 one-step stages, one of 4 (new steps 11-14, old 12-15), one of 1.
    Stage i of the new window takes the old stage that holds its start + 1; state i + 1
    (block i) the old state that holds its step + 1, clamped to the old window.
    """
    stages = Stages(fine_steps=8, coarse_steps=4)
    old, new = stages.at(0).grid(16), stages.at(1).grid(16)
    assert old.lengths == (1,) * 8 + (4, 4)
    assert new.lengths == (1,) * 11 + (4, 1)
    stage, state = _shifted_blocks(new, old)
    assert stage.tolist() == [1, 2, 3, 4, 5, 6, 7, 8, 8, 8, 8, 9, 9]
    assert state.tolist() == [1, 2, 3, 4, 5, 6, 7, 7, 7, 7, 8, 9, 9]


def test_the_time_map_is_hvacsims():
    """The peer's block map against hvacsim's own (NlpSession's time index) on its models.

    For every change of alignment: the stage each flow u[k] and dynamics row starts from,
    and the state each x[k+1], slack s[k+1] and comfort row starts from.
    """
    from hvacsim.mpc.solver import NlpSession

    sc = load_scenario(SCENARIO, ["controller.stages={fine: 2h, coarse: 1h}"])
    ctrl = ClosedLoop(sc).controller
    W = ctrl.base.horizon_steps

    def sources(new, old, names):
        """(name, first index) -> the first index of the component it starts from."""
        out = {}
        for times_new, times_old in (
            (new.var_times, old.var_times),
            (new.con_times, old.con_times),
        ):
            full = times_new.map_from(times_old)
            for p, key in enumerate(times_new.keys):
                if key[0] in names and full[p] >= 0 and key[2] == 0:
                    out[key[:2]] = times_old.keys[full[p]][1]
        return out

    for a, b in ((0, 1), (1, 2), (2, 3), (3, 0)):
        st_old, mdl_old = ctrl._model_for(W, a)
        st_new, mdl_new = ctrl._model_for(W, b)
        found = sources(
            NlpSession(mdl_new), NlpSession(mdl_old), {"u", "x", "s", "dynamics", "comfort_low"}
        )
        stage, state = _shifted_blocks(st_new.stage_grid, st_old.stage_grid)
        for k in range(st_new.stage_grid.count):
            assert found["u", k] == found["dynamics", k] == stage[k], (a, b, k)
            assert found["x", k + 1] == found["s", k + 1] == state[k] + 1, (a, b, k)
            assert found["comfort_low", k + 1] == state[k] + 1, (a, b, k)
