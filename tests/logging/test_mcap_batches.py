"""The twin hands a CDR `McapRecorder` its cycles in batches (`CycleBatch`): the log holds the very
messages the recorder writes from one `CycleRecord` per cycle, and an interrupt at any point leaves
a finalized log with every cycle the loop captured, on every channel."""

from __future__ import annotations

import json
import signal
import struct
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from twin.logging import McapRecorder, read_run
from twin.logging.channels import PER_CYCLE_TOPICS
from twin.logging.validate import validate
from twin.scenario import load_scenario
from twin.sim.loop import build_twin
from twin.sim.recording import BATCH_CYCLES

SCENARIOS = Path(__file__).parents[2] / "scenarios"
# four drives on three axes; gravity and dwells; a machine description (belt, motor limits); an
# encoder fault; drive latency; the user's SCL program in the PLC seat
CASES = [("dual_racking", "ruckig"), ("xyz_pick_place", "scl"), ("belt_pick_place", "ruckig"),
         ("xyz_fault_encoder", "ruckig"), ("xyz_drive_latency", "ruckig"), ("stage_point_to_point_scl_program", "scl")]


def _messages(path: Path) -> dict[str, list[tuple[int, bytes]]]:
    """(log time, payload) of every message, per topic, in file order."""
    out: dict[str, list[tuple[int, bytes]]] = {}
    with open(path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages(log_time_order=False):
            out.setdefault(channel.topic, []).append((message.log_time, bytes(message.data)))
    return out


def _twin(name: str, backend: str = "ruckig"):
    return build_twin(load_scenario(SCENARIOS / f"{name}.yaml"), backend)


@pytest.mark.parametrize("name, backend", CASES, ids=[f"{n}-{b}" for n, b in CASES])
def test_batched_log_has_the_same_messages_as_the_per_record_log(tmp_path, name, backend):
    batched, per_record = McapRecorder(tmp_path / "batched.mcap"), McapRecorder(tmp_path / "records.mcap")
    per_record.batched = False  # takes one CycleRecord per cycle, as from any other producer
    assert batched.batched
    result = _twin(name, backend).run([batched, per_record])  # the same run, the same compute times
    a, b = _messages(tmp_path / "batched.mcap"), _messages(tmp_path / "records.mcap")
    assert result.cycles > BATCH_CYCLES and sorted(a) == sorted(b)
    for topic in PER_CYCLE_TOPICS:
        assert len(a[topic]) == result.cycles
        assert a[topic] == b[topic], topic
    assert validate(tmp_path / "batched.mcap") == []


class _StopAt:
    """A progress callback that raises KeyboardInterrupt (a Ctrl-C) in cycle `cycle` (a multiple of 100)."""

    def __init__(self, cycle: int):
        self.cycle = cycle

    def __call__(self, simulated_time: float, done: int, steps: int) -> None:
        if round(simulated_time * 1000) == self.cycle + 1:
            raise KeyboardInterrupt


@pytest.mark.parametrize("cycle", [100, 1300])  # in the first batch; in the third
def test_ctrl_c_mid_batch_logs_every_captured_cycle(tmp_path, cycle):
    """The progress report runs after the recorder feed: the cycle it interrupts is captured."""
    path = tmp_path / "run.mcap"
    with pytest.raises(KeyboardInterrupt):
        _twin("dual_racking").run([McapRecorder(path)], _StopAt(cycle))
    run = read_run(path)
    assert validate(path) == [] and run.complete and run.closed["cycles"] == str(cycle + 1)
    assert [run.counts[t] for t in PER_CYCLE_TOPICS] == [cycle + 1] * 4
    assert run.output["cycle"].tolist() == list(range(cycle + 1))
    full = tmp_path / "full.mcap"
    _twin("dual_racking").run([McapRecorder(full)])
    head = {t: m[: cycle + 1] for t, m in _messages(full).items() if t in PER_CYCLE_TOPICS}
    output = run.output.dtype.fields["otg_compute_time"][1]  # wall clock: differs from run to run
    for topic, messages in _messages(path).items():
        if topic in PER_CYCLE_TOPICS:
            strip = (lambda m: m[:output] + m[output + 8:]) if topic == "/otg/output" else (lambda m: m)
            assert [(t, strip(m)) for t, m in messages] == [(t, strip(m)) for t, m in head[topic]], topic


def test_ctrl_c_during_a_batch_waits_until_the_batch_is_on_every_channel(tmp_path):
    path = tmp_path / "run.mcap"
    recorder = McapRecorder(path)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)

    class _Interrupting:
        """The /otg/output channel, raising SIGINT at its message `at` (in the second batch)."""

        def __init__(self, channel, at: int):
            self.channel, self.at, self.count = channel, at, 0

        def log(self, payload, stamp):
            self.count += 1
            if self.count == self.at:
                signal.raise_signal(signal.SIGINT)
            self.channel.log(payload, stamp)

    start = recorder.start

    def start_and_wrap(*args):
        start(*args)
        recorder._output = _Interrupting(recorder._output, BATCH_CYCLES + 7)

    recorder.start = start_and_wrap  # type: ignore[method-assign]
    try:
        with pytest.raises(KeyboardInterrupt):
            _twin("dual_racking").run([recorder])
    finally:
        signal.signal(signal.SIGINT, previous)
    run = read_run(path)
    assert validate(path) == [] and run.complete and run.closed["cycles"] == str(2 * BATCH_CYCLES)
    assert [run.counts[t] for t in PER_CYCLE_TOPICS] == [2 * BATCH_CYCLES] * 4


def test_live_view_gets_the_batched_cycles(tmp_path):
    """A client subscribed before the first cycle receives /otg/output batch by batch: messages of
    the file, in order (best effort: a slow client may miss some, never gets others)."""
    from test_mcap_live import _Client

    path = tmp_path / "live.mcap"
    recorder = McapRecorder(path, live=True, port=0)
    start = recorder.start
    clients = []

    def start_and_subscribe(*args):
        start(*args)
        client = _Client(recorder.server.port)
        channels: dict[str, int] = {}
        while "/otg/output" not in channels:
            opcode, payload = client.receive()
            message = json.loads(payload) if opcode == 1 else {}
            if message.get("op") == "advertise":
                channels.update({c["topic"]: c["id"] for c in message["channels"]})
        client.send_json({"op": "subscribe", "subscriptions": [{"id": 3, "channelId": channels["/otg/output"]}]})
        clients.append(client)

    recorder.start = start_and_subscribe  # type: ignore[method-assign]
    result = _twin("dual_racking").run([recorder])
    received = []
    client = clients[0]
    while len(received) < 300:
        opcode, data = client.receive()
        if opcode == 2 and data[0] == 1:
            subscription, log_time = struct.unpack_from("<IQ", data, 1)
            received.append((log_time, data[1 + 4 + 8:]))
    client.sock.close()
    logged = _messages(path)["/otg/output"]
    assert len(logged) == result.cycles
    position = {message: k for k, message in enumerate(logged)}
    indices = [position[m] for m in received]  # each one is a logged message …
    assert indices == sorted(indices) and len(set(indices)) == len(indices)  # … in the log's order


def test_result_rows_in_small_chunks_give_the_same_run_and_log(tmp_path, monkeypatch):
    """Batches that straddle the result rows' chunks (512 cycles against chunks of 700 rows) and a
    table of many chunks: the same log as from records, the same result arrays as one big chunk."""
    from twin.sim.observers import ResultRows

    expected = _twin("dual_racking").run([])
    monkeypatch.setattr(ResultRows, "CHUNK", 700)
    batched, per_record = McapRecorder(tmp_path / "batched.mcap"), McapRecorder(tmp_path / "records.mcap")
    per_record.batched = False
    result = _twin("dual_racking").run([batched, per_record])
    assert result.cycles == expected.cycles > 5 * 700
    for name in ("setpoint", "measured", "actual", "tool", "following_error", "effort", "result", "recalculated"):
        assert np.array_equal(getattr(result, name), getattr(expected, name)), name
    a, b = _messages(tmp_path / "batched.mcap"), _messages(tmp_path / "records.mcap")
    assert all(a[topic] == b[topic] for topic in PER_CYCLE_TOPICS)
