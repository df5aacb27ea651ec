"""`otg: {stages_per_cycle: N}`: the SCL FB's bounded-cost mode in the twin; scenarios/xyz_pick_place_bounded.yaml
fits a 1 ms cycle on a CPU 1515-2 by the cost model where the one-call FB overruns it."""

from __future__ import annotations

import numpy as np
import pytest
from twin_paths import SCENARIOS

import twin
from twin.otg.backends import OtgUnavailable

BOUNDED = SCENARIOS / "xyz_pick_place_bounded.yaml"


def _overrun(r):
    (check,) = [c for c in r.checks if c.name == "cycle_overrun"]
    return check


@pytest.mark.slow
def test_the_bounded_mode_fits_the_cycle_the_one_call_fb_overruns():
    bounded = twin.run_scenario(BOUNDED, otg="scl")
    one_call = twin.run_scenario(BOUNDED, otg="scl", overrides={"otg.stages_per_cycle": 0})
    assert bounded.passed and _overrun(bounded).passed and _overrun(bounded).value < 1e-3
    assert not _overrun(one_call).passed and _overrun(one_call).value > 2e-3
    # every move starts later by the calculation's latency (359 calls for 3 axes) and ends where it did
    assert len(bounded.time) > len(one_call.time)
    assert np.allclose(bounded.setpoint[-1], one_call.setpoint[-1], rtol=0.0, atol=1e-12)


def test_the_bounded_mode_needs_the_scl_backend_and_a_count():
    with pytest.raises(OtgUnavailable, match="bounded-cost mode of the SCL FB"):
        twin.run_scenario(BOUNDED, otg="ruckig", overrides={"plc.cpu": None})
    with pytest.raises(twin.ScenarioError, match="otg.stages_per_cycle"):
        twin.load_scenario(BOUNDED, {"otg.stages_per_cycle": -1})
