"""Runs as a library: `run_scenario(scenario, …) -> RunResult`, the same run the CLI makes.

    import twin
    r = twin.run_scenario("scenarios/stage_point_to_point.yaml", overrides={"axes.x.max_velocity": 0.5})
    r.passed, r.checks, r.summary()

Errors: `ScenarioError` (file, overrides), `ModelError`, `OtgUnavailable`, `FeedbackUnsupported`,
`OutputUnavailable` (an MCAP path that cannot be written) — all `ValueError`s with a located message.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from twin.scenario import LoadedScenario, load_scenario
from twin.sim.recording import Recorder
from twin.sim.result import RunResult

Progress = Callable[[float, int, int], None]  # (simulated time [s], steps done, steps)


class OutputUnavailable(ValueError):
    """An output (MCAP log) that cannot be written."""


def load(scenario: str | Path | LoadedScenario, overrides: Mapping[str, Any] | None = None) -> LoadedScenario:
    """A loaded scenario from a path (with `overrides` applied) or as given (then without overrides)."""
    if isinstance(scenario, LoadedScenario):
        if overrides:
            return load_scenario(scenario.path, {**scenario.overrides, **overrides})
        return scenario
    return load_scenario(scenario, overrides)


def mcap_recorder(path: str | Path, *, encoding: str | None = None, live: bool = False,
                  port: int = 8765) -> Recorder:
    """The MCAP logger for `path`, per-cycle channels in `encoding` ("cdr", the default, or "json"); raises
    `OutputUnavailable` when it cannot be written."""
    from twin.logging import LogError, McapRecorder
    from twin.logging.writer import DEFAULT_ENCODING

    try:
        return McapRecorder(str(path), live=live, port=port, encoding=encoding or DEFAULT_ENCODING)
    except LogError as exc:
        raise OutputUnavailable(str(exc)) from None


def run_scenario(
    scenario: str | Path | LoadedScenario,
    *,
    otg: str = "scl",
    overrides: Mapping[str, Any] | None = None,
    mcap: str | Path | None = None,
    mcap_encoding: str | None = None,
    recorders: Sequence[Recorder] = (),
    progress: Progress | None = None,
) -> RunResult:
    """Load (a path, with `overrides`), build and run a scenario with the `otg` backend, judge it with
    its checks. `mcap`: also write an MCAP log there (`mcap_encoding`: "cdr", the default as
    on the command line, or "json"); `recorders`: more `Recorder`s to feed."""
    from twin.sim.loop import build_twin

    loaded = load(scenario, overrides)
    twin = build_twin(loaded, otg)
    all_recorders = list(recorders)
    if mcap is not None:
        all_recorders.insert(0, mcap_recorder(mcap, encoding=mcap_encoding))
    metadata = {"otg_backend": otg}
    if loaded.overrides:
        import json

        metadata["overrides"] = json.dumps(loaded.overrides, sort_keys=True)
    result = twin.run(all_recorders, progress, metadata)
    result.scenario_path = str(loaded.path)
    result.model_path = str(loaded.model.path)
    result.overrides = dict(loaded.overrides)
    result.warnings = list(loaded.warnings)
    return result.judge(loaded.scenario.checks)
