"""Fan and chiller power, battery state of charge and PV power, checked by hand.

The components (:class:`AirHandler`, :class:`PaperBattery`, :class:`SplitBattery`) are
called through the small functions below, one zone or one battery at a time."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hvacsim.components.air_handler import AirHandler
from hvacsim.components.battery import PaperBattery, SplitBattery, split_net_power
from hvacsim.components.pv import PaperPV


def pv_power_kw(solar_w_m2, rated_kw: float) -> np.ndarray:
    return PaperPV(rated_kw=rated_kw).power_kw(solar_w_m2)


def air_handler(ts, rated_w, rated_flow, cp=1005.0, cop=3.5, dp=0.0) -> AirHandler:
    m = len(np.atleast_1d(ts))
    return AirHandler(
        supply_air_temp_c=np.broadcast_to(np.asarray(ts, float), (m,)).copy(),
        flow_min_kg_s=np.zeros(m),
        flow_max_kg_s=np.full(m, 10.0),
        fan_rated_power_w=np.broadcast_to(np.asarray(rated_w, float), (m,)).copy(),
        fan_rated_flow_kg_s=np.broadcast_to(np.asarray(rated_flow, float), (m,)).copy(),
        cp_air_j_per_kg_k=cp,
        cop=cop,
        return_ratio=dp,
        power_max_kw=100.0,
    )


def fan_power_kw(flow, rated_w, rated_flow) -> np.ndarray:
    """Each zone's fan power [kW], one single-zone air handler per zone."""
    return np.array(
        [
            air_handler([13.0], [rated_w[z]], [rated_flow[z]]).fan_power_kw(flow[z : z + 1])
            for z in range(len(flow))
        ]
    )


def chiller_power_kw(flow, room, t_out, ts, cp, cop, dp):
    return air_handler(ts, np.zeros(len(ts)), np.ones(len(ts)), cp, cop, dp).chiller_power_kw(
        flow, room, t_out
    )


def soc_next_paper(soc, power_kw, dt_h, capacity_kwh, efficiency, decay) -> float:
    bat = PaperBattery(
        capacity_kwh=capacity_kwh,
        soc_initial=0.5,
        charge_max_kw=10.0,
        discharge_max_kw=10.0,
        efficiency=efficiency,
        decay_per_step=decay,
    )
    return bat.soc_next(soc, power_kw, dt_h)


def soc_next_split(soc, charge_kw, discharge_kw, dt_h, capacity_kwh, eta_c, eta_d, decay) -> float:
    bat = SplitBattery(
        model="split",
        capacity_kwh=capacity_kwh,
        soc_initial=0.5,
        charge_max_kw=10.0,
        discharge_max_kw=10.0,
        charge_efficiency=eta_c,
        discharge_efficiency=eta_d,
        decay_per_step=decay,
    )
    return bat.soc_after(soc, bat.stored_kw(charge_kw, discharge_kw), dt_h)


# ------------------------------------------------------------------------- fans
def test_fan_power_cubic_law_single_zone():
    # 600 W at 1 kg/s; half the flow → (1/2)³ of the power = 75 W
    p = fan_power_kw(np.array([0.5]), np.array([600.0]), np.array([1.0]))
    assert_allclose(p, [0.075], rtol=1e-12, atol=0)


def test_fan_power_per_zone_and_at_rated_and_zero_flow():
    flow = np.array([0.0, 1.2, 0.3])
    rated_w = np.array([600.0, 800.0, 250.0])
    rated_flow = np.array([1.0, 1.2, 0.6])
    # zone 0: no flow; zone 1: at rated flow; zone 2: (0.3/0.6)³ · 250 W = 31.25 W
    assert_allclose(
        fan_power_kw(flow, rated_w, rated_flow), [0.0, 0.8, 0.03125], rtol=1e-12, atol=1e-15
    )


def test_fan_power_doubles_cubically():
    p1 = fan_power_kw(np.array([0.2]), np.array([600.0]), np.array([1.0]))
    p2 = fan_power_kw(np.array([0.4]), np.array([600.0]), np.array([1.0]))
    assert p2[0] == pytest.approx(8.0 * p1[0], rel=1e-12)


# ---------------------------------------------------------------------- chiller
FLOW = np.array([0.5, 0.8])  # kg/s
ROOM = np.array([24.0, 22.0])  # °C
T_OUT = 30.0
TS = np.array([13.0, 14.0])
CP = 1005.0
COP = 3.5


def test_chiller_all_outdoor_air():
    # mixed air = outdoor air: 1005 · (0.5·(30−13) + 0.8·(30−14)) = 1005 · 21.3 W
    heat_w = 1005.0 * (0.5 * 17.0 + 0.8 * 16.0)
    expected_kw = heat_w / 3.5 / 1000.0  # 6.11614... kW
    got = chiller_power_kw(FLOW, ROOM, T_OUT, TS, CP, COP, 0.0)
    assert isinstance(got, float)
    assert got == pytest.approx(expected_kw, rel=1e-12)
    assert got == pytest.approx(6.116142857142857, rel=1e-12)


def test_chiller_with_return_air():
    # d_p = 0.3: mixed_1 = 0.3·24 + 0.7·30 = 28.2, mixed_2 = 0.3·22 + 0.7·30 = 27.6
    heat_w = 1005.0 * (0.5 * (28.2 - 13.0) + 0.8 * (27.6 - 14.0))  # 1005 · 18.48
    got = chiller_power_kw(FLOW, ROOM, T_OUT, TS, CP, COP, 0.3)
    assert got == pytest.approx(heat_w / 3.5 / 1000.0, rel=1e-12)
    assert got == pytest.approx(5.3064, rel=1e-12)


def test_chiller_of_several_steps_is_one_power_per_step():
    """Steps × zones in, one power per step out, each the hand value of its step."""
    flows = np.array([FLOW, np.zeros(2), 2.0 * FLOW])
    rooms = np.array([ROOM, ROOM, ROOM + 1.0])
    t_out = np.array([30.0, 25.0, 32.0])
    got = chiller_power_kw(flows, rooms, t_out, TS, CP, COP, 0.3)
    assert got.shape == (3,)
    assert got[0] == pytest.approx(5.3064, rel=1e-12)  # test_chiller_with_return_air
    assert got[1] == 0.0
    mixed = 0.3 * (ROOM + 1.0) + 0.7 * 32.0
    assert got[2] == pytest.approx(1005.0 * np.sum(2.0 * FLOW * (mixed - TS)) / 3.5e3, rel=1e-12)


def test_chiller_zero_flow_is_zero():
    got = chiller_power_kw(np.zeros(2), ROOM, T_OUT, TS, CP, COP, 0.3)
    assert got == pytest.approx(0.0, abs=1e-15)


# ----------------------------------------------------------------------- battery
Q = 6.0  # kWh
DT_H = 0.25
NU = 1.0e-4


def test_soc_paper_charging():
    # (1 − 1e-4)·0.5 + 0.95·1.5·0.25/6 = 0.49995 + 0.059375
    got = soc_next_paper(0.5, 1.5, DT_H, Q, 0.95, NU)
    assert got == pytest.approx(0.559325, rel=1e-12)


def test_soc_paper_discharging_uses_the_same_factor():
    # the paper's model multiplies a discharge by ρ as well: 0.49995 − 0.059375
    got = soc_next_paper(0.5, -1.5, DT_H, Q, 0.95, NU)
    assert got == pytest.approx(0.440575, rel=1e-12)


def test_soc_paper_idle_only_decays():
    assert soc_next_paper(0.8, 0.0, DT_H, Q, 0.95, 0.01) == pytest.approx(0.792, rel=1e-12)
    assert soc_next_paper(0.8, 0.0, DT_H, Q, 0.95, 0.0) == pytest.approx(0.8, rel=1e-15)


def test_soc_split_charging():
    # η_c = 0.95: 0.49995 + 0.95·1.5·0.25/6
    got = soc_next_split(0.5, 1.5, 0.0, DT_H, Q, 0.95, 0.9, NU)
    assert got == pytest.approx(0.559325, rel=1e-12)


def test_soc_split_discharging_divides_by_efficiency():
    # η_d = 0.9: 0.49995 − (1.5/0.9)·0.25/6 = 0.49995 − 0.0694444…
    got = soc_next_split(0.5, 0.0, 1.5, DT_H, Q, 0.95, 0.9, NU)
    assert got == pytest.approx(0.49995 - 1.5 / 0.9 * 0.25 / 6.0, rel=1e-12)
    assert got == pytest.approx(0.43050555555555555, rel=1e-12)


def test_soc_split_loses_more_than_paper_on_discharge():
    paper = soc_next_paper(0.5, -1.5, DT_H, Q, 0.95, NU)
    split = soc_next_split(0.5, 0.0, 1.5, DT_H, Q, 0.95, 0.95, NU)
    # paper: −0.95·E, split: −E/0.95 — the split model drains more
    assert paper - split == pytest.approx((1 / 0.95 - 0.95) * 1.5 * 0.25 / 6.0, rel=1e-10)


def test_soc_split_both_directions():
    got = soc_next_split(0.4, 2.0, 1.0, 0.5, 10.0, 0.9, 0.8, 0.0)
    # 0.4 + (0.9·2 − 1/0.8)·0.5/10 = 0.4 + 0.55·0.05 = 0.4275
    assert got == pytest.approx(0.4275, rel=1e-12)


@pytest.mark.parametrize(
    ("net", "expected"),
    [(2.0, (2.0, 0.0)), (-1.5, (0.0, 1.5)), (0.0, (0.0, 0.0))],
)
def test_split_net_power(net, expected):
    ch, dis = split_net_power(net)
    assert ch == pytest.approx(expected[0], abs=0)
    assert dis == pytest.approx(expected[1], abs=0)
    assert ch >= 0 and dis >= 0
    assert ch - dis == pytest.approx(net, abs=0)


# --------------------------------------------------------------------------- PV
def test_pv_power_at_half_stc():
    got = pv_power_kw(np.array([500.0]), 4.0)
    assert_allclose(got, [2.0], rtol=1e-12, atol=0)


def test_pv_power_array_and_zero():
    got = pv_power_kw(np.array([0.0, 250.0, 1000.0, 1100.0]), 4.0)
    assert_allclose(got, [0.0, 1.0, 4.0, 4.4], rtol=1e-12, atol=1e-15)


def test_pv_power_rejects_negative_irradiance():
    with pytest.raises(ValueError, match="negative"):
        pv_power_kw(np.array([100.0, -1.0]), 4.0)
    with pytest.raises(ValueError, match="negative"):
        pv_power_kw(-0.5, 4.0)
