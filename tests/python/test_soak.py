"""The soak of ``scripts/soak.py`` (``make soak``), small: 256 aircraft for 400 steps (102 400
aircraft-steps, about 100 faults) instead of 4096 for 10⁷.

It asserts what the full run asserts: no non-finite observation or signal after any step, every
refused fault refused by name with the Fleet unchanged, every restore bit-identical, every fault
kind injected, and the resident set growing less than the soak's bound after the warm-up.
"""

from __future__ import annotations

import sys

from conftest import REPO

sys.path.insert(0, str(REPO / "scripts"))
import soak  # noqa: E402

AIRCRAFT = 256
STEPS = 400


def test_soak_small() -> None:
    r = soak.run(aircraft=AIRCRAFT, aircraft_steps=AIRCRAFT * STEPS, seed=0, log=lambda _: None)
    print(r.report())
    assert r.steps == STEPS and r.aircraft_steps == 102_400
    assert r.non_finite == 0
    assert r.failures == []
    assert sorted(r.faults) == sorted(soak.FAULT_KINDS)
    assert all(n >= 1 for n in r.faults.values()), r.faults
    assert r.rss_growth <= soak.rss_limit(AIRCRAFT) == 5 << 20
    assert r.ok


def test_soak_command_line() -> None:
    assert soak.main(["--aircraft", "8", "--aircraft-steps", "800", "--seed", "3"]) == 0


def test_the_soak_notices_a_fault_that_is_accepted_or_changes_the_fleet() -> None:
    s = soak.Soak(aircraft=4, seed=0)
    s.refused("a call that raises nothing", "velocity", lambda: None)
    s.refused(
        "a call that raises after moving the Fleet",
        "position",
        lambda: (s.fleet.reset(), s.fleet.set_state(position=[[0.0, 0.0]])),
    )
    assert s.result.failures == [
        "step 0: a call that raises nothing was accepted",
        "step 0: a call that raises after moving the Fleet was refused but changed the Fleet",
    ]


def test_the_soak_reports_an_exception_and_stops() -> None:
    s = soak.Soak(aircraft=4, seed=0)
    s.fleet.controls.flags.writeable = False  # so the first step cannot copy the controls in
    r = s.run(steps=400, log=lambda _: None)
    assert r.steps == 0 and not r.ok
    assert r.failures[0].startswith(
        "step 0: a step raised ArgumentError: controls: the Fleet cannot write its controls array"
    ), r.failures
    assert r.failures[0].endswith("; the soak stopped there")
