"""The Foxglove layout for a `ruckig-twin run --mcap` log: one position plot per drive and one
velocity and acceleration plot per OTG DoF, as many as the log has (`ruckig-twin layout RUN.mcap`);
for a run of an SCL program with digital I/O, a state-transitions panel of its inputs and outputs.

The layout uses Foxglove's layout file format (Layouts → Import from file): a 3D view and the log
on the left; tabs of plots on the right, by drive (the run's `axis_names`, in their order) and by
OTG DoF index.
"""

from __future__ import annotations

import json
from pathlib import Path

from twin.logging.channels import TOPIC_IO

LIMIT_COLOR = "#e03131"


def _series(path: str, label: str, color: str | None = None) -> dict:
    series = {"value": path, "enabled": True, "timestampMethod": "receiveTime", "label": label}
    if color:
        series["color"] = color
    return series


def _plot(title: str, series: list[dict], y_label: str) -> dict:
    return {
        "title": title,
        "paths": series,
        "showXAxisLabels": True,
        "showYAxisLabels": True,
        "showLegend": True,
        "legendDisplay": "floating",
        "showPlotValuesInLegend": True,
        "isSynced": True,
        "xAxisVal": "timestamp",
        "yAxisLabel": y_label,
        "sidebarDimension": 240,
    }


def _split(ids: list[str], direction: str):
    """The panels side by side in `direction`, split in halves (each half its share of the space)."""
    if len(ids) == 1:
        return ids[0]
    half = (len(ids) + 1) // 2
    return {"direction": direction, "first": _split(ids[:half], direction), "second": _split(ids[half:], direction),
            "splitPercentage": 100 * half / len(ids)}


def _grid(ids: list[str]):
    """The panels in two rows (one row for one or two panels)."""
    if len(ids) <= 2:
        return _split(ids, "row")
    half = (len(ids) + 1) // 2
    return {"direction": "column", "first": _split(ids[:half], "row"), "second": _split(ids[half:], "row")}


def layout(drives: list[str], dofs: int, target: tuple[float, float, float] = (0.0, 0.0, 0.0), distance: float = 3.0,
           io: tuple[list[str], list[str]] = ([], [])) -> dict:
    """The layout for a run with these drives (`axis_names`) and OTG DoFs; the 3D camera looks at
    `target` [m] from `distance` [m]; `io`: the names of an SCL program's digital inputs and outputs."""
    panels: dict[str, dict] = {}
    tabs = []

    def plot(panel_id: str, title: str, series: list[dict], y_label: str) -> str:
        panels[f"Plot!{panel_id}"] = _plot(title, series, y_label)
        return f"Plot!{panel_id}"

    position = [
        plot(f"position{i}", f"drive {i} ({name}): setpoint vs encoder position", [
            _series(f"/axes.axes[{i}].setpoint_position", "setpoint"),
            _series(f"/axes.axes[{i}].measured_position", "encoder"),
        ], "m or rad")
        for i, name in enumerate(drives)
    ]
    tabs.append({"title": "Position", "layout": _grid(position)})
    following = plot("following_error", "following error (setpoint − actual) per drive", [
        _series(f"/axes.axes[{i}].following_error", name) for i, name in enumerate(drives)
    ], "m or rad")
    tabs.append({"title": "Following error", "layout": following})
    for quantity, field, limit in (("Velocity", "new_velocity", "velocity_limit"),
                                   ("Acceleration", "new_acceleration", "acceleration_limit")):
        ids = [
            plot(f"{field}{i}", f"DoF {i}: setpoint {quantity.lower()} and limits", [
                _series(f"/otg/output.{field}[{i}]", "setpoint"),
                _series(f"/otg/output.{limit}_max[{i}]", "max", LIMIT_COLOR),
                _series(f"/otg/output.{limit}_min[{i}]", "min", LIMIT_COLOR),
            ], quantity.lower())
            for i in range(dofs)
        ]
        tabs.append({"title": quantity, "layout": _grid(ids)})
    effort = plot("effort", "drive effort (force or torque command)", [
        _series(f"/axes.axes[{i}].effort", name) for i, name in enumerate(drives)
    ], "N or N·m")
    otg = plot("otg", "OTG result, recalculations and compute time", [
        _series("/otg/output.result", "result"),
        _series("/otg/output.recalculated", "recalculated"),
        _series("/otg/output.otg_compute_time", "compute time [s]"),
    ], "")
    tabs.append({"title": "Effort and OTG", "layout": {"direction": "column", "first": effort, "second": otg}})
    inputs, outputs = io
    if inputs or outputs:
        panels["StateTransitions!io"] = {"isSynced": True, "paths": [
            {"value": f"{TOPIC_IO}.{group}.{name}", "label": f"{group[:-1]} {name}", "enabled": True,
             "timestampMethod": "receiveTime"}
            for group, names in (("inputs", inputs), ("outputs", outputs)) for name in names]}
        tabs.append({"title": "PLC I/O", "layout": "StateTransitions!io"})

    panels["Tab!plots"] = {"activeTabIdx": 0, "tabs": tabs}
    panels["3D!twin"] = {
        "followTf": "world",
        "scene": {"transforms": {"showLabel": False, "axisScale": 0.3}},
        "cameraState": {"distance": round(distance, 3), "perspective": True, "phi": 55, "thetaOffset": 35,
                        "target": [round(c, 3) for c in target], "targetOffset": [0, 0, 0], "targetOrientation": [0, 0, 0, 1],
                        "fovy": 45, "near": 0.01, "far": 500},
        "topics": {"/scene": {"visible": True}, "/live/scene": {"visible": True}},
        "layers": {"grid": {"layerId": "foxglove.Grid", "visible": True, "size": 4, "divisions": 20,
                            "frameId": "world", "position": [0, 0, 0], "rotation": [0, 0, 0]}},
    }
    panels["RosOut!log"] = {"searchTerms": [], "minLogLevel": 1, "topicToRender": "/log"}
    return {
        "configById": panels,
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": {"speed": 1},
        "layout": {
            "direction": "row",
            "first": {"direction": "column", "first": "3D!twin", "second": "RosOut!log", "splitPercentage": 65},
            "second": "Tab!plots",
            "splitPercentage": 38,
        },
    }


def render(drives: list[str], dofs: int, target=(0.0, 0.0, 0.0), distance: float = 3.0,
           io: tuple[list[str], list[str]] = ([], [])) -> str:
    return json.dumps(layout(drives, dofs, target, distance, io), indent=2, ensure_ascii=False) + "\n"


def camera(run) -> tuple[tuple[float, float, float], float]:
    """Target and distance [m] that frame the machine: the centre of its fixed geoms (world-frame
    primitives of the scene) and of its moving frames at the first cycle."""
    points = [p for entity in (run.scene or {}).get("entities", []) if entity["frame_id"] == "world"
              for kind in ("cubes", "spheres", "cylinders") for p in (item["pose"]["position"] for item in entity[kind])]
    points = [(p["x"], p["y"], p["z"]) for p in points] + [tuple(pose[:3]) for pose in run.transforms[:1].reshape(-1, 7)]
    if not points:
        return (0.0, 0.0, 0.0), 3.0
    low = [min(p[k] for p in points) for k in range(3)]
    high = [max(p[k] for p in points) for k in range(3)]
    span = max(high[k] - low[k] for k in range(3))
    return tuple((low[k] + high[k]) / 2 for k in range(3)), max(1.0, 3.5 * span)


def write_for_log(log: Path, out: Path) -> None:
    """Write the layout for the run in `log`; raises `twin.logging.LogError` for a file that is not one."""
    from twin.logging import read_run

    run = read_run(log)
    io = (list(run.io[0]["inputs"]), list(run.io[0]["outputs"])) if run.io else ([], [])
    out.write_text(render(run.axis_names, run.dofs, *camera(run), io=io))
