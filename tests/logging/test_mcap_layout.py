"""The Foxglove layout generated for a log has one plot per drive and DoF of that run, every path it
plots exists in the run's schemas, and bad input gets a clear error."""

from __future__ import annotations

import json
import math
import re

import pytest
from mcap_synthetic import drive

from twin.cli import main as cli_main
from twin.logging import McapRecorder
from twin.logging.channels import TOPIC_AXES, TOPIC_LOG, TOPIC_OUTPUT, TOPIC_SCENE, axes_message, output_message
from twin.logging.json_cycle import message_schema

_PATH = re.compile(r"^(/[\w/]+)\.(\w+)(?:\[(\d+)\])?(?:\.(\w+))?$")


def _generator():
    from twin.logging import layout

    return layout


def _leaves(node):
    if isinstance(node, str):
        yield node
    else:
        yield from _leaves(node["first"])
        yield from _leaves(node["second"])


@pytest.mark.parametrize("drives, dofs", [(["x", "y1", "y2", "z"], 3), (["x", "y", "z"], 3), (["x"], 1)])
def test_one_plot_per_drive_and_dof(drives, dofs):
    layout = _generator().layout(drives, dofs)
    tabs = {tab["title"]: sorted(_leaves(tab["layout"])) for tab in layout["configById"]["Tab!plots"]["tabs"]}
    assert tabs["Position"] == sorted(f"Plot!position{i}" for i in range(len(drives)))
    assert tabs["Velocity"] == sorted(f"Plot!new_velocity{i}" for i in range(dofs))
    assert tabs["Acceleration"] == sorted(f"Plot!new_acceleration{i}" for i in range(dofs))
    panels = layout["configById"]
    assert [panels[f"Plot!position{i}"]["title"].split(":")[0] for i in range(len(drives))] == [
        f"drive {i} ({name})" for i, name in enumerate(drives)]
    assert [s["label"] for s in panels["Plot!following_error"]["paths"]] == drives
    _check_paths(layout, len(drives), dofs)


def test_the_layout_written_for_a_log(tmp_path, capsys):
    log = tmp_path / "run.mcap"
    drive(McapRecorder(log), 40)
    assert cli_main(["layout", str(log)]) == 0
    layout = json.loads(log.with_suffix(".layout.json").read_text())
    assert [tab["title"] for tab in layout["configById"]["Tab!plots"]["tabs"]][0] == "Position"
    assert sorted(p for p in layout["configById"] if p.startswith("Plot!position")) == ["Plot!position0", "Plot!position1"]
    camera = layout["configById"]["3D!twin"]["cameraState"]
    assert camera["distance"] >= 1.0 and all(math.isfinite(c) for c in camera["target"])
    _check_paths(layout, 2, 2)


def test_a_program_with_digital_io_gets_a_state_transitions_panel_of_it():
    from twin.logging.channels import IO_SCHEMA_NAME, io_schema

    layout = _generator().layout(["x"], 1, io=(["estop", "part_present"], ["gripper"]))
    tabs = {tab["title"]: tab["layout"] for tab in layout["configById"]["Tab!plots"]["tabs"]}
    assert tabs["PLC I/O"] == "StateTransitions!io"
    paths = [p["value"] for p in layout["configById"]["StateTransitions!io"]["paths"]]
    assert paths == ["/plc/io.inputs.estop", "/plc/io.inputs.part_present", "/plc/io.outputs.gripper"]
    schema = json.loads(io_schema(["estop", "part_present"], ["gripper"]))
    assert schema["title"] == IO_SCHEMA_NAME
    for path in paths:   # each path is a boolean of the channel's schema
        _, group, name = path.split(".")
        assert schema["properties"][group]["properties"][name] == {"type": "boolean"}
    assert "PLC I/O" not in {tab["title"] for tab in _generator().layout(["x"], 1)["configById"]["Tab!plots"]["tabs"]}


def test_a_file_that_is_not_a_log_gets_a_clear_error(tmp_path, capsys):
    bad = tmp_path / "notes.mcap"
    bad.write_text("not an mcap\n")
    assert cli_main(["layout", str(bad)]) == 2
    assert capsys.readouterr().err == f"error: {bad}: not an MCAP file\n"
    assert not bad.with_suffix(".layout.json").exists()


def _check_paths(layout: dict, drives: int, dofs: int) -> None:
    """Every panel is placed and every plotted path exists in the schemas of such a run (both encodings)."""
    panels = layout["configById"]
    placed = list(_leaves(layout["layout"]))
    for tab in panels["Tab!plots"]["tabs"]:
        placed += _leaves(tab["layout"])
    assert sorted(placed) == sorted(panels)

    fields = {
        TOPIC_AXES: axes_message(drives).dtype,
        TOPIC_OUTPUT: output_message(dofs).dtype,
    }
    json_schemas = {TOPIC_AXES: message_schema(axes_message(drives)), TOPIC_OUTPUT: message_schema(output_message(dofs))}
    plotted = 0
    for config in panels.values():
        for series in config.get("paths", []):
            topic, field, index, sub = _PATH.match(series["value"]).groups()
            dtype = fields[topic]
            assert field in dtype.names, series["value"]
            element = dtype[field]
            if sub:
                assert element.base.names and sub in element.base.names, series["value"]
            assert (index is not None) == (element.shape != ()), series["value"]
            assert index is None or int(index) < element.shape[0], series["value"]
            node = json_schemas[topic]["properties"][field]  # the JSON encoding has the same path
            if index is not None:
                assert node["type"] == "array" and int(index) < node["maxItems"], series["value"]
                node = node["items"]
            if sub:
                node = node["properties"][sub]
            assert node["type"] in ("number", "integer", "boolean"), series["value"]
            plotted += 1
    assert plotted == 4 * drives + 6 * dofs + 3  # position (2), following error, effort; v and a with limits; OTG
    assert set(panels["3D!twin"]["topics"]) >= {TOPIC_SCENE}
    assert panels["RosOut!log"]["topicToRender"] == TOPIC_LOG
