"""State estimators: the Kalman filter against scipy's Riccati solution and the truth."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_discrete_are

from hvacsim.estimators import FullStateEstimator, KalmanFilter
from hvacsim.plants.rc import RCPlant
from hvacsim.scenario import load_scenario
from hvacsim.simulate import structure_of
from hvacsim.system import Control, Disturbance, Measurement, StepData


@pytest.fixture(scope="module")
def paper(scenarios_dir):
    sc = load_scenario(scenarios_dir / "paper-occupancy-2-loads.yaml")
    return structure_of(sc)


def _data(measurement: Measurement, d: np.ndarray) -> StepData:
    w = 1
    return StepData(
        measurement=measurement,
        disturbances=d[None, :],
        price_per_kwh=np.zeros(w),
        load_kw=np.zeros(w),
        pv_kw=np.zeros(w),
        temp_min_c=np.full((w, 1), np.nan),
        temp_max_c=np.full((w, 1), np.nan),
        occupied=np.zeros(w),
    )


def _run(st, kf, steps, seed=1):
    """The exact RC plant under random flows and weather, filtered; returns the truth
    and the estimates at every step."""
    rng = np.random.default_rng(seed)
    n = len(st.thermal.node_names)
    plant = RCPlant(st, np.linspace(22.0, 30.0, n), None)
    m = plant.reset()
    truth, est = [], []
    for _ in range(steps):
        d = np.array([rng.uniform(18, 34), rng.uniform(0, 800), rng.uniform(0, 1500)])
        data = _data(m, d)
        est.append(kf.estimate(data))
        truth.append(m.node_temps_c)
        u = Control(np.array([rng.uniform(0.0, 0.8)]), 0.0)
        kf.applied(u, data)
        m = plant.step(u, Disturbance(*d, load_kw=0.0, pv_kw=0.0))
    return np.array(truth), np.array(est)


def test_the_gain_converges_to_the_riccati_solution(paper):
    th = paper.thermal
    q, r = 0.05, 0.1
    kf = KalmanFilter(paper, process_std_k=q, measurement_std_k=r)
    _run(paper, kf, 1000)  # the walls' slow modes take some 10 days to settle
    n = len(th.node_names)
    # steady-state a-priori covariance of x⁺ = A x + w, y = C x + e (scipy's DARE)
    p_prior = solve_discrete_are(th.a.T, th.c.T, q**2 * np.eye(n), r**2 * np.eye(1))
    s = th.c @ p_prior @ th.c.T + r**2
    p_post = p_prior - p_prior @ th.c.T @ np.linalg.solve(s, th.c @ p_prior)
    np.testing.assert_allclose(kf.p, p_post, rtol=0, atol=1e-6 * np.abs(p_post).max())


def test_the_estimate_converges_to_the_plants_state(paper):
    kf = KalmanFilter(paper)  # starts with every node at the first room reading
    truth, est = _run(paper, kf, 1000)
    first_error = np.abs(est[0] - truth[0]).max()
    assert first_error > 2.0  # the nodes start 22 … 30 °C apart
    # only the room is measured; the walls, floor and ceiling are inferred through the model
    assert np.abs(est[-100:] - truth[-100:]).max() < 0.01


def test_checkpoint_and_restore_continue_the_same_filter(paper):
    a = KalmanFilter(paper)
    _run(paper, a, 10)
    b = KalmanFilter(paper)
    b.restore(a.checkpoint())
    np.testing.assert_array_equal(b.x, a.x)
    np.testing.assert_array_equal(b.p, a.p)


def test_full_state_needs_the_nodes():
    m = Measurement(room_temps_c=np.array([24.0]), soc=None)
    with pytest.raises(ValueError, match="room temperatures only"):
        FullStateEstimator().estimate(_data(m, np.zeros(3)))
    nodes = np.array([20.0, 21.0, 24.0])
    got = FullStateEstimator().estimate(_data(Measurement(nodes[2:], None, nodes), np.zeros(3)))
    np.testing.assert_array_equal(got, nodes)
