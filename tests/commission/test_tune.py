"""ruckig-twin tune: a shorter takt with every check passing, a resumable study, located errors."""

import signal
import subprocess
import sys
import time

import optuna
import pytest
import sqlalchemy.exc
import yaml
from commission_paths import PICK_PLACE, ROOT

PARAMS = ["--param", "axes.x.max_jerk=300..3000:log", "--param", "axes.x.max_acceleration=8..25",
          "--param", "axes.y.max_acceleration=8..25"]


def study(out):
    return optuna.load_study(study_name="xyz-pick-place", storage=f"sqlite:///{out / 'tune.db'}")


def takt(code_out_err_summary):
    return next(c for c in code_out_err_summary["checks"] if c["name"] == "takt")["value"]


@pytest.mark.slow
def test_tune_finds_a_shorter_takt_that_passes_every_check(cli, tmp_path):
    out = tmp_path / "tune"
    code, _, err = cli("tune", PICK_PLACE, *PARAMS, "--require", "following_error<=2e-5", "--trials", "6",
                       "--workers", "1", "--seed", "2", "--out", out)
    assert code == 0, err
    overlay = yaml.safe_load((out / "best.yaml").read_text())
    assert set(overlay) == {"axes.x.max_jerk", "axes.x.max_acceleration", "axes.y.max_acceleration"}
    base_json, best_json = tmp_path / "base.json", tmp_path / "best.json"
    assert cli("run", PICK_PLACE, "--json", base_json, "--quiet")[0] == 0
    code, _, err = cli("run", PICK_PLACE, "--overrides", out / "best.yaml", "--json", best_json, "--quiet")
    assert code == 0, err  # every check passes with the overlay
    import json

    base, best = json.loads(base_json.read_text()), json.loads(best_json.read_text())
    assert takt(best) < takt(base)
    fe = next(c for c in best["checks"] if c["name"] == "following_error")["value"]
    assert fe <= 2e-5
    trial = next(t for t in study(out).trials if t.params == overlay)
    assert trial.values[0] == takt(best)  # the overlay reproduces the trial exactly
    def fe_of(t):
        return next(c["value"] for c in t.user_attrs["row"]["checks"] if c["name"] == "following_error")

    feasible = [t for t in study(out).trials if t.user_attrs["row"]["passed"] and fe_of(t) <= 2e-5]
    assert trial.values[0] == min(t.values[0] for t in feasible)
    assert (out / "trials.csv").read_text().count("\n") == 7
    assert "Best trial" in (out / "report.html").read_text()


@pytest.mark.slow
def test_sigint_then_resume_continues_the_study(tmp_path):
    out = tmp_path / "tune"
    args = [sys.executable, "-m", "twin.cli", "tune", str(PICK_PLACE), *PARAMS, "--trials", "400",
            "--workers", "1", "--seed", "5", "--out", str(out)]
    child = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    complete = 0
    while complete < 3 and time.monotonic() < deadline and child.poll() is None:
        time.sleep(0.3)
        if (out / "tune.db").exists():
            try:
                complete = sum(t.state.name == "COMPLETE" for t in study(out).trials)
            except (KeyError, optuna.exceptions.StorageInternalError, sqlalchemy.exc.SQLAlchemyError):
                complete = 0  # the study (its tables) is being created by the child at this moment
    assert child.poll() is None, child.communicate()
    child.send_signal(signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 130, err
    assert "Traceback" not in err
    first = study(out).trials
    done = [t for t in first if t.state.name == "COMPLETE"]
    cut = [t for t in first if t.user_attrs.get("interrupted")]
    assert len(done) >= 3 and len(done) < 400  # (so many that the signal always comes first)
    assert all(t.state.name == "FAIL" for t in cut) and len(cut) <= 1
    assert not [t for t in first if t.state.name == "RUNNING"]

    total = len(done) + 2
    again = subprocess.run([*args[:args.index("--trials") + 1], str(total), *args[args.index("--trials") + 2:]],
                           cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert again.returncode in (0, 1), again.stderr
    second = study(out).trials
    numbers = [t.number for t in second]
    assert len(numbers) == len(set(numbers))  # no trial twice
    finished = [t for t in second if t.state.is_finished() and not t.user_attrs.get("interrupted")]
    assert len(finished) == total  # the count grew to the requested total, no more
    kept = {t.number: t.params for t in done}
    assert {t.number: t.params for t in second if t.number in kept} == kept  # earlier trials untouched
    assert min(t.number for t in second if t.number not in kept and not t.user_attrs.get("interrupted")) \
        > max(kept)


def test_require_on_a_missing_check_names_it(cli, tmp_path):
    out = tmp_path / "tune"
    code, _, err = cli("tune", PICK_PLACE, *PARAMS, "--require", "torque_reserve>=0.15", "--trials", "2",
                       "--out", out)
    assert code == 2
    assert "--require 'torque_reserve>=0.15'" in err and "no check 'torque_reserve'" in err
    assert "Traceback" not in err and not out.exists()


def test_an_existing_study_with_other_settings_is_refused(cli, tmp_path):
    from twin.api import load
    from twin.commission.space import parse_range
    from twin.commission.tune import Tune

    out = tmp_path / "tune"
    out.mkdir()
    loaded = load(PICK_PLACE)
    made = Tune(PICK_PLACE, "scl", {}, [parse_range("axes.x.max_jerk=300..3000:log", loaded)], ["takt"], [],
                f"sqlite:///{out / 'tune.db'}", "xyz-pick-place")
    made.open_study()
    code, _, err = cli("tune", PICK_PLACE, "--param", "axes.x.max_jerk=300..900", "--trials", "2", "--out", out)
    assert code == 2 and "params" in err and "--study NAME" in err
    assert len(study(out).trials) == 0


@pytest.mark.slow
def test_two_tune_commands_share_one_study_in_rdb_storage(tmp_path):
    """What two hosts do with a shared RDB server, here with processes on one SQLite file: a second command
    continues the study the first left (sharing, deterministic), then two at once bring it to its total
    without running a trial twice (which of them runs how many is up to the race)."""
    storage = f"sqlite:///{tmp_path / 'shared.db'}"

    def command(trials: int, seed: int) -> list[str]:
        return [sys.executable, "-m", "twin.cli", "tune", str(PICK_PLACE), *PARAMS, "--trials", str(trials),
                "--workers", "1", "--storage", storage, "--study", "shared", "--seed", str(seed),
                "--out", str(tmp_path / f"host{seed}")]

    for trials, seed in ((3, 1), (5, 2)):
        done = subprocess.run(command(trials, seed), cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    trials = optuna.load_study(study_name="shared", storage=storage).trials
    assert len(trials) == 5  # the second command added two to the three of the first
    assert len({t.user_attrs["asked_by"] for t in trials}) == 2  # both commands ran trials of the one study

    children = [subprocess.Popen(command(10, seed), cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True) for seed in (3, 4)]
    for child in children:
        _, err = child.communicate(timeout=300)
        assert child.returncode == 0, err
    trials = optuna.load_study(study_name="shared", storage=storage).trials
    assert 10 <= len(trials) <= 11  # each stops when the study holds 10; both may finish one at the end
    assert len({t.number for t in trials}) == len(trials)
    assert all(t.state.name == "COMPLETE" for t in trials)


@pytest.mark.slow
def test_two_objectives_give_a_pareto_front(cli, tmp_path):
    from twin.commission.tune import pareto_front

    out = tmp_path / "tune"
    code, _, err = cli("tune", PICK_PLACE, "--param", "axes.x.max_jerk=300..3000:log", "--minimize", "takt",
                       "--minimize", "following_error", "--trials", "4", "--workers", "1", "--seed", "1",
                       "--out", out)
    assert code == 0, err
    s = optuna.load_study(study_name="xyz-pick-place", storage=f"sqlite:///{out / 'tune.db'}")
    front = pareto_front(s.trials)
    assert front and all(len(t.values) == 2 for t in front)
    for t in front:  # nothing feasible dominates a front member
        assert not any(o.values[0] <= t.values[0] and o.values[1] <= t.values[1] and o.values != t.values
                       for o in s.trials if o.state.name == "COMPLETE" and o.user_attrs["row"]["passed"])
    overlay = yaml.safe_load((out / "best.yaml").read_text())
    assert overlay == min(front, key=lambda t: t.values).params
    assert 'alt="Pareto front"' in (out / "report.html").read_text()
