"""A log stays valid when the run raises, is interrupted with Ctrl-C, or the process dies."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from mcap_synthetic import drive

from twin.logging import LogError, McapRecorder, read_run
from twin.logging.channels import PER_CYCLE_TOPICS
from twin.logging.validate import validate
from twin.logging.writer import part_path


@pytest.fixture
def ctrl_c_reaches_python():
    """Ctrl-C raises KeyboardInterrupt here even when this run was started with SIGINT ignored (a shell's
    background job): the tests below are about what happens when it does."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _sigint_default() -> None:
    """In a child before exec: SIGINT back to its default, so that its Python raises KeyboardInterrupt."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _assert_valid_with(path: Path, cycles: int) -> None:
    assert path.exists() and not part_path(path).exists()
    assert validate(path) == []
    run = read_run(path)
    assert run.complete and run.closed["cycles"] == str(cycles)
    assert [run.counts[t] for t in PER_CYCLE_TOPICS] == [cycles] * 4
    assert run.output["cycle"].tolist() == list(range(cycles))


@pytest.mark.parametrize("encoding", ["json", "cdr"])
@pytest.mark.parametrize("cycles", [0, 123])
def test_ctrl_c_mid_run_leaves_a_finalized_log(tmp_path, cycles, encoding):
    path = tmp_path / "run.mcap"
    with pytest.raises(KeyboardInterrupt):
        drive(McapRecorder(path, encoding=encoding), cycles=400, interrupt_at=cycles)
    _assert_valid_with(path, cycles)


class _FailingAfter:
    """Wraps a recorder; the run loop raises (as a failing OTG or check would) after n cycles."""

    def __init__(self, recorder, n):
        self.recorder, self.n = recorder, n

    def start(self, *args):
        self.recorder.start(*args)

    def cycle(self, record, data):
        if record.index == self.n:
            raise RuntimeError("simulated failure in the run loop")
        self.recorder.cycle(record, data)

    def event(self, *args):
        self.recorder.event(*args)

    def close(self):
        self.recorder.close()


def test_an_exception_mid_run_leaves_a_finalized_log(tmp_path):
    path = tmp_path / "run.mcap"
    with pytest.raises(RuntimeError, match="simulated"):
        drive(_FailingAfter(McapRecorder(path), 77), cycles=400)
    _assert_valid_with(path, 77)


def test_close_is_idempotent_and_a_never_started_recorder_writes_nothing(tmp_path):
    path = tmp_path / "run.mcap"
    recorder = McapRecorder(path)
    recorder.close()
    recorder.close()
    assert not path.exists() and not part_path(path).exists()
    recorder = McapRecorder(path)
    drive(recorder, cycles=10)
    recorder.close()
    _assert_valid_with(path, 10)


def test_an_unwritable_path_is_refused_before_the_run(tmp_path):
    for path in (tmp_path / "missing" / "run.mcap", tmp_path):
        with pytest.raises(LogError, match="cannot write a log there"):
            McapRecorder(path)


def test_a_killed_process_leaves_a_readable_part_file(tmp_path):
    """No close at all (os._exit): PATH never appears, PATH.part holds every completed chunk."""
    path = tmp_path / "run.mcap"
    script = textwrap.dedent(
        f"""
        import os, sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        import mcap_synthetic
        from twin.logging import McapRecorder
        recorder = McapRecorder({str(path)!r})
        recorder.close = lambda: os._exit(3)  # die where the run loop would finalize
        mcap_synthetic.drive(recorder, cycles=3000)
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                          env={**os.environ, "MUJOCO_GL": "egl"})
    assert done.returncode == 3, done.stderr
    assert not path.exists()
    run = read_run(part_path(path))
    assert not run.complete and run.closed is None
    assert 0 < run.cycles < 3000  # the unfinished last chunk is lost
    assert run.output["cycle"].tolist()[: run.cycles] == list(range(run.cycles))
    assert validate(part_path(path)) != []  # not finalized: the validator says so


@pytest.mark.parametrize("encoding", ["json", "cdr"])
def test_ctrl_c_on_ruckig_twin_run_leaves_a_finalized_log(tmp_path, encoding):
    """SIGINT to the real command while it logs a shipped scenario: exit 130, a finalized log. A hold
    of 60 s keeps the run going past the signal (its moves alone are over in a tenth of a second)."""
    path = tmp_path / "run.mcap"
    root = Path(__file__).parents[2]
    scenario = tmp_path / "dual_racking_held.yaml"
    text = (root / "scenarios" / "dual_racking.yaml").read_text().replace("../models", str(root / "models"))
    scenario.write_text(text + "hold: 60.0\n")
    process = subprocess.Popen(
        [sys.executable, "-m", "twin.cli", "run", str(scenario), "--otg", "ruckig", "--mcap", str(path), "--quiet",
         "--mcap-encoding", encoding],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env={**os.environ, "MUJOCO_GL": "egl"},
        preexec_fn=_sigint_default,
    )
    try:
        for _ in range(600):  # wait (at most 60 s) until the recorder has opened its file
            if part_path(path).exists() or process.poll() is not None:
                break
            time.sleep(0.1)
        time.sleep(0.2)  # into the cycles (past the first batch)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=120)
    finally:
        process.kill()
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    assert validate(path) == [] and not part_path(path).exists()
    run = read_run(path)
    assert run.complete and int(run.closed["cycles"]) == run.cycles and run.encoding == encoding
    assert run.cycles > 0 and [run.counts[t] for t in PER_CYCLE_TOPICS] == [run.cycles] * 4


def test_ctrl_c_between_the_log_calls_of_a_cycle_waits_for_the_cycle(tmp_path, ctrl_c_reaches_python):
    path = tmp_path / "run.mcap"
    recorder = McapRecorder(path)

    class _SignalOnCycle:
        """Starts the recorder, then makes its /otg/output channel receive SIGINT in cycle 50."""

        def start(self, *args):
            recorder.start(*args)
            channel = recorder._output
            count = [0]

            class _Interrupting:
                def log(self, payload, stamp):
                    count[0] += 1
                    if count[0] == 51:
                        signal.raise_signal(signal.SIGINT)
                    channel.log(payload, stamp)

            recorder._output = _Interrupting()

        def cycle(self, record, data):
            recorder.cycle(record, data)

        def event(self, *args):
            recorder.event(*args)

        def close(self):
            recorder.close()

    with pytest.raises(KeyboardInterrupt):
        drive(_SignalOnCycle(), cycles=400)
    _assert_valid_with(path, 51)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # restored by close
