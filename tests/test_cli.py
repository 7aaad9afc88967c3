"""The command line: JSON shapes, round trips with the library, errors without tracebacks."""

import json
import subprocess
import sys

import pandas as pd
import pytest

from quartercar import Case as qc_case
from quartercar import build_model, closed_loop
from quartercar.analysis import analytic_band_statistics, modal_analysis
from quartercar.cli import main
from quartercar.control import design_lqr
from quartercar.road.roughness import RoadRoughness
from quartercar.specs.controllers import LqrSpec


def run(capsys, *argv):
    """Exit code, stdout and stderr; stderr without the road-model notes every default road gives (ISO 8608
    extrapolated in 50-500 Hz at 20 m/s: tested in tests/road/test_enveloping.py)."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    err = "".join(line for line in err.splitlines(keepends=True) if "ISO 8608 defines the road spectrum" not in line)
    return code, out, err


@pytest.mark.parametrize("model", ["lfm", "hfm-rt", "hfm-rb"])
@pytest.mark.parametrize("parameters", ["c-class", "test-vehicle-front"])
def test_modal_json_matches_library(capsys, model, parameters):
    code, out, _ = run(capsys, "modal", "--model", model, "--parameters", parameters, "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"model", "modes", "real_poles"}
    expected = modal_analysis(build_model(model, parameters))
    assert [m["label"] for m in data["modes"]] == [m.label for m in expected.modes]
    for got, want in zip(data["modes"], expected.modes):
        assert {"label", "damped_frequency_hz", "natural_frequency_hz", "damping_ratio"} <= set(got)
        assert got["damped_frequency_hz"] == pytest.approx(want.damped_frequency_hz, rel=1e-12)


def test_modal_table_and_csv(capsys):
    code, out, _ = run(capsys, "modal", "--model", "hfm-rb")
    assert code == 0 and "ring" in out and "top-mount" in out
    code, out, _ = run(capsys, "modal", "--model", "lfm", "--format", "csv")
    assert out.splitlines()[0].startswith(",kind,label,damped_frequency_hz")


def test_bands_json_shape_and_values(capsys):
    code, out, _ = run(
        capsys,
        "bands",
        "--model",
        "hfm-rb",
        "--controller",
        "lqr",
        "--actuator",
        "first-order",
        "--road-class",
        "D",
        "--speed",
        "25",
        "--method",
        "continuous",
        "--format",
        "json",
    )
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"bands", "force_rms", "body_acc_wk_rms", "units", "settings"}  # continuous: no coherence
    assert data["units"]["body_acc 0-20"] == "m/s^2" and data["units"]["tire_load 0-20"] == "N"
    assert set(data["bands"]) == {"0-20", "20-50", "50-500"}
    assert set(data["bands"]["0-20"]) == {"body_acc", "susp_defl", "tire_load"}
    assert set(data["bands"]["50-500"]) == {"body_acc"}
    from quartercar.model.actuators import with_first_order_lag

    model = build_model("hfm-rb")
    stats = analytic_band_statistics(
        closed_loop(with_first_order_lag(model), design_lqr(model).feedback), RoadRoughness.from_class("D", 25.0)
    )
    assert data["bands"]["50-500"]["body_acc"] == pytest.approx(stats.bands["50-500"]["body_acc"], rel=1e-12)
    assert data["force_rms"] == pytest.approx(stats.force_rms, rel=1e-12)
    assert data["settings"]["road"]["gd_n0_m3"] == pytest.approx(1024e-6)


def test_bands_gd_n0_and_table(capsys):
    code, out, _ = run(capsys, "bands", "--model", "lfm", "--gd-n0", "2.56e-4")
    assert code == 0 and "body_acc 50-500" in out


def test_lqr_json(capsys):
    code, out, _ = run(capsys, "lqr", "--model", "hfm-rb", "--weights", "40,100,40,16", "--format", "json")
    data = json.loads(out)
    gains = data["designs"][0]["gain"]
    assert code == 0 and set(gains) == set(build_model("hfm-rb").state_names)
    assert gains["body_vel"] == pytest.approx(design_lqr(build_model("hfm-rb")).feedback.to_dict()["body_vel"])


def test_bode_writes_and_refuses_to_overwrite(capsys, tmp_path):
    target = tmp_path / "bode.png"
    code, out, _ = run(capsys, "bode", "--model", "lfm,hfm-rt,hfm-rb", "--out", str(target))
    assert code == 0 and target.stat().st_size > 10_000
    code, _, err = run(capsys, "bode", "--model", "lfm", "--out", str(target))
    assert code == 2 and "exists" in err
    code, _, _ = run(capsys, "bode", "--model", "lfm", "--controller", "lqr", "--out", str(target), "--overwrite")
    assert code == 0
    svg = tmp_path / "b.svg"
    assert run(capsys, "bode", "--model", "hfm-rb", "--output", "ring_acc", "--out", str(svg))[0] == 0
    assert svg.read_text().startswith("<?xml")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["modal", "--model", "hfm-rbb"], "did you mean 'hfm-rb'"),
        (["modal", "--model", "lfm,hfm-rt"], "needs one"),
        (["bands", "--model", "lfm", "--parameters", "c-clas"], "did you mean 'c-class'"),
        (["bands", "--model", "lfm", "--parameters", "missing.toml"], "does not exist"),
        (["bands", "--model", "lfm", "--road-class", "Z"], "ISO 8608 road class 'Z'"),
        (["bands", "--model", "lfm", "--speed", "-3"], "must be > 0"),
        (["bands", "--model", "lfm", "--controller", "lqr", "--weights", "1,2"], "4 values"),
        (["bands", "--model", "lfm", "--controller", "lqr", "--weights", "a,b,c,d"], "4 comma-separated numbers"),
        (["bode", "--model", "lfm", "--output", "ring_acc", "--out", "x.png"], "unknown output 'ring_acc'"),
        (["bode", "--model", "lfm", "--out", "x.jpg"], ".png, .svg or .pdf"),
        (["modal", "--model", "lfm", "--actuator", "first-order", "--actuator-bandwidth", "-1"], "must be > 0"),
        (["pareto", "--out", "p", "--controllers", "lqr,lqgg"], "did you mean 'lqg'"),
        (["pareto", "--out", "p", "--hf-weights", "0,-1"], "must be finite and >= 0"),
        (["semiactive-study", "--out", "p", "--laws", "skyhok"], "did you mean 'skyhook'"),
        (["semiactive-study", "--out", "p", "--valve-ms", "-5"], "must be finite and >= 0"),
        (["noise", "--model", "hfm-rb", "--out", "p"], "needs --ntf FILE"),
        (["noise", "--model", "hfm-rb", "--out", "p", "--ntf", "x.csv", "--references", "wheel_accel"], "wheel_acc'?"),
        (["noise", "--model", "hfm-rb", "--out", "p", "--ntf", "missing.csv"], "NTF file 'missing.csv' does not exist"),
        (["noise", "--model", "lfm", "--out", "p", "--ntf", "x.csv", "--references", "ring_acc"], "not an output"),
    ],
)
def test_user_errors_exit_2_with_a_message(capsys, argv, message):
    code, out, err = run(capsys, *argv)
    assert code == 2 and message in err and "Traceback" not in err and out == ""


def test_bad_parameter_file(capsys, tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("base = 'c-class'\n[parameters]\nbushing_stifness = 5e5\n")
    code, _, err = run(capsys, "modal", "--model", "hfm-rb", "--parameters", str(path))
    assert code == 2 and "did you mean 'bushing_stiffness'" in err and str(path) in err


def test_identity_warning_is_printed_not_raised(capsys, tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text(
        "base = 'c-class'\n[parameters]\nsuspension_stiffness = 2e4\nbushing_stiffness = 2e5\n"
        "strut_stiffness = 20548.0\n"
    )
    code, out, err = run(capsys, "bands", "--model", "hfm-rb", "--parameters", str(path), "--format", "json")
    assert code == 0 and json.loads(out)["bands"]
    assert "warning: parameter set" in err and "does not hold" in err and "set strut_stiffness = 22222.2" in err


@pytest.mark.parametrize("argv", [["modal"], ["frobnicate"], ["bands", "--model", "lfm", "--format", "xml"], []])
def test_bad_usage_exits_2(argv, capsys):
    assert main(argv) == 2
    assert "usage: quartercar" in capsys.readouterr().err


def test_entry_point_help():
    result = subprocess.run([sys.executable, "-m", "quartercar.cli", "--help"], capture_output=True, text=True)
    assert result.returncode == 0
    for command in ("modal", "bode", "lqr", "bands", "study"):
        assert command in result.stdout
    for command in ("modal", "bode", "lqr", "bands", "simulate", "study"):
        sub = subprocess.run(
            [sys.executable, "-m", "quartercar.cli", command, "--help"], capture_output=True, text=True
        )
        assert sub.returncode == 0 and "usage: quartercar" in sub.stdout


def test_bands_time_has_the_analytic_shape(capsys):
    argv = ["bands", "--model", "hfm-rb", "--controller", "lqr", "--actuator", "first-order", "--format", "json"]
    code, out, _ = run(capsys, *argv)
    analytic = json.loads(out)
    code, out, err = run(capsys, *argv, "--method", "time", "--duration", "30", "--control-rate", "1000", "--seed", "3")
    assert code == 0, err
    timed = json.loads(out)
    assert set(timed["bands"]) == set(analytic["bands"])
    for band, values in timed["bands"].items():
        assert set(values) == set(analytic["bands"][band])
    assert {"J_u", "force_peak", "force_rms"} <= set(timed)
    assert timed["settings"]["seed"] == 3 and timed["settings"]["method"] == "time"
    # 28 s of record: the 0-20 Hz body acceleration within ~10 % of the continuous-loop value
    assert timed["bands"]["0-20"]["body_acc"] == pytest.approx(analytic["bands"]["0-20"]["body_acc"], rel=0.1)


def test_bands_time_errors(capsys):
    code, _, err = run(capsys, "bands", "--model", "lfm", "--method", "time", "--control-rate", "20000")
    assert code == 2 and "above the plant rate 10000 Hz" in err and "--control-rate" in err
    code, _, err = run(capsys, "bands", "--model", "lfm", "--method", "time", "--duration", "1")
    assert code == 2 and "transient" in err


def test_simulate_writes_outputs(capsys, tmp_path):
    scenario = tmp_path / "case.toml"
    scenario.write_text(
        '[model]\nname = "hfm-rb"\n[controller]\nkind = "lqr"\n[actuator]\nkind = "first-order"\n'
        "[run]\nduration_s = 6\nseed = 2\n"
    )
    out = tmp_path / "run"
    code, stdout, err = run(capsys, "simulate", str(scenario), "--out", str(out))
    assert code == 0, err
    import numpy as np

    with np.load(out / "signals.npz") as data:  # closed here: an unclosed file warns at collection
        assert set(data.files) == {"time_s", "body_acc", "susp_defl", "tire_load", "force", "wheel_acc"}
        assert data["force"].size == 60_000
    metrics = json.loads((out / "metrics.json").read_text())
    assert {"bands", "force_rms", "J_u", "force_peak", "settings"} <= set(metrics)
    assert metrics["settings"]["run"]["seed"] == 2
    assert (out / "psd_body_acc.png").is_file() and (out / "psd.csv").is_file()


def test_simulate_bad_scenario(capsys, tmp_path):
    scenario = tmp_path / "case.toml"
    scenario.write_text("[loop]\ncontrol_rate_hz = 30000\n")
    code, _, err = run(capsys, "simulate", str(scenario), "--out", str(tmp_path / "o"))
    assert code == 2 and "case.toml" in err and "[loop] control_rate_hz = 30000 Hz is above" in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("name", ["c-class", "test-vehicle-front"])
def test_parameters_show_toml_is_a_parameter_file_with_identical_results(capsys, tmp_path, name):
    code, toml_text, _ = run(capsys, "parameters", "show", name, "--format", "toml")
    assert code == 0
    path = tmp_path / "mine.toml"
    path.write_text(toml_text)
    argv = ["bands", "--model", "hfm-rb", "--controller", "lqr", "--actuator", "first-order", "--format", "json"]
    _, built_in, _ = run(capsys, *argv, "--parameters", name)
    code, from_file, err = run(capsys, *argv, "--parameters", str(path))
    assert code == 0 and err == ""
    assert json.loads(from_file) == json.loads(built_in)
    code, table, _ = run(capsys, "parameters", "show", str(path))
    assert code == 0 and "bushing_stiffness" in table and "N/m" in table


def test_parameters_show_json_and_errors(capsys):
    code, out, _ = run(capsys, "parameters", "show", "c-class", "--format", "json")
    assert code == 0 and json.loads(out)["parameters"]["sprung_mass"] == 300.0
    code, _, err = run(capsys, "parameters", "show", "c-clas")
    assert code == 2 and "did you mean 'c-class'" in err


def test_model_names_are_case_insensitive(capsys):
    code, out, _ = run(capsys, "modal", "--model", "HFM-RB", "--format", "json")
    assert code == 0 and json.loads(out)["model"] == "P-HFM-RB"


def test_the_recorded_command_is_the_argv_main_received(capsys, tmp_path):
    scenario = tmp_path / "case.toml"
    scenario.write_text("[model]\nname = 'lfm'\n[run]\nduration_s = 3\n")
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "o")]) == 0
    manifest = json.loads((tmp_path / "o" / "quartercar-manifest.json").read_text())
    assert manifest["command"] == f"quartercar simulate {scenario} --out {tmp_path / 'o'}"


def test_bands_side_by_side_are_exact_when_every_controller_is_linear(capsys):
    code, out, _ = run(capsys, "bands", "--model", "HFM-RB", "--controller", "passive,lqr", "--weights", "10,100,40,16")
    assert code == 0
    header, columns = out.splitlines()[:2]
    assert "model hfm-rb, parameters c-class, road ISO 8608 class C at 20 m/s" in header
    passive, lqr_text = header.split("passive: ")[1].split("; lqr: ")
    assert "exact integrals of the continuous loop" in passive and "exact, sampled-data loop at 1000 Hz" in lqr_text
    assert columns.split() == ["unit", "passive", "lqr"]
    lqr = qc_case("hfm-rb", controller=LqrSpec(weights=(10, 100, 40, 16))).bands()
    row = next(line for line in out.splitlines() if line.startswith("body_acc 50-500"))
    cells = row.split()  # metric (two words), unit, passive, lqr
    assert cells[2] == "m/s^2" and float(cells[4]) == pytest.approx(lqr.value("50-500", "body_acc"), rel=1e-5)
    code, out, _ = run(capsys, "bands", "--model", "lfm", "--controller", "passive,lqr", "--format", "json")
    data = json.loads(out)
    assert set(data["controllers"]) == {"passive", "lqr"} and list(data["settings"]["controllers"]) == [
        "passive",
        "lqr",
    ]
    assert [c["method"] for c in data["settings"]["controllers"].values()] == ["continuous", "sampled"]
    code, out, _ = run(capsys, "bands", "--model", "lfm", "--controller", "passive,lqr", "--format", "csv")
    assert [line for line in out.splitlines() if not line.startswith("#")][0] == "metric,unit,passive,lqr"


def test_bands_side_by_side_each_kind_uses_its_own_method(capsys):
    argv = ["bands", "--model", "lfm", "--controller", "lqr,skyhook", "--duration", "6", "--c-max", "3000"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    header = out.splitlines()[0]
    lqr, skyhook = header.split("lqr: ")[1].split("; skyhook: ")
    assert "exact, sampled-data loop" in lqr and "time domain: the sampled loop at 1000 Hz" in skyhook
    assert "6 s record" in skyhook
    assert out.splitlines()[1].split() == ["unit", "lqr", "skyhook"]
    said = [line for line in err.splitlines() if "dynamic tire load" not in line]  # the LFM's tire is near lift-off
    assert "damper_force_rms" in out and said == []  # --c-max goes to skyhook only, no warning
    code, _, err = run(capsys, "bands", "--model", "lfm", "--controller", "lqr,skyhook", "--method", "analytic")
    assert code == 2 and "controller 'skyhook' is not a linear time-invariant loop" in err


def test_one_table_for_every_controller_the_actuator_where_there_is_one(capsys):
    argv = ["bands", "--model", "hfm-rb", "--controller", "passive,lqr,lqg,skyhook", "--actuator", "first-order"]
    code, out, err = run(capsys, *argv, "--duration", "6")
    assert code == 0, err
    header, columns = out.splitlines()[:2]
    assert columns.split() == ["unit", "passive", "lqr", "lqg", "skyhook"]
    for kind in ("lqr", "lqg"):
        assert f"{kind}: actuator first-order" in header
    assert "passive: no actuator (no force)" in header  # each column as it ran (issue 32)
    assert "skyhook: no force actuator" in header and "time domain" in header.split("skyhook: ")[1]
    code, out, err = run(capsys, *argv, "--duration", "6", "--format", "json")
    settings = json.loads(out)["settings"]["controllers"]
    assert settings["skyhook"]["actuator"] is None and settings["lqr"]["actuator"] == "first-order"
    assert settings["passive"]["actuator"] is None
    code, out, err = run(capsys, *argv, "--duration", "6", "--format", "csv")
    comments = [line for line in out.splitlines() if line.startswith("#")]  # pandas: read_csv(..., comment="#")
    assert comments[1:] == [f"# {kind}: {settings[kind]['description']}" for kind in settings]
    assert out.splitlines()[len(comments)] == "metric,unit,passive,lqr,lqg,skyhook"


def test_lqg_sensors_from_the_command_line(capsys):
    argv = [
        "bands",
        "--model",
        "hfm-rb",
        "--controller",
        "lqg",
        "--sensors",
        "body_acc,wheel_acc",
        "--method",
        "analytic",
    ]
    argv += ["--format", "json"]
    code, out, err = run(capsys, *argv)
    assert code == 0, err
    from quartercar.specs.controllers import LqgSpec

    expected = qc_case("hfm-rb", controller=LqgSpec(sensors=("body_acc", "wheel_acc"))).bands("continuous")
    assert json.loads(out)["bands"]["50-500"]["body_acc"] == pytest.approx(expected.value("50-500", "body_acc"))
    code, _, err = run(capsys, "bands", "--model", "hfm-rb", "--controller", "lqg", "--sensors", "body_accel")
    assert code == 2 and "did you mean 'body_acc'" in err and "--sensors" in err


def test_every_flag_has_a_placeholder_and_a_warning_prints_once(capsys):
    from quartercar.cli import build_parser

    for name, sub in build_parser()._subparsers._group_actions[0].choices.items():
        for action in sub._actions:
            takes_value = action.nargs != 0 and action.option_strings and action.dest != "help"
            if takes_value and not action.choices:  # None: argparse shows the dest (MODEL); "" shows nothing
                assert action.metavar is None or action.metavar.strip(), f"{name} {action.option_strings[0]}"
    code, _, err = run(capsys, "bands", "--model", "lfm", "--controller", "passive", "--hf-weight", "10")
    assert code == 0 and err.count("--hf-weight does not apply") == 1


def test_cli_errors_speak_of_flags(capsys):
    code, _, err = run(capsys, "modal", "--model", "lfm", "--actuator", "first-order", "--actuator-bandwidth", "-5")
    assert code == 2 and "--actuator-bandwidth must be > 0" in err and "[actuator]" not in err
    code, _, err = run(capsys, "bands", "--model", "lfm", "--speed", "-3")
    assert code == 2 and "--speed must be > 0" in err and "[road]" not in err


def test_a_damper_range_below_the_passive_damping_warns(capsys):
    code, _, err = run(
        capsys, "bands", "--model", "hfm-rb", "--controller", "skyhook", "--c-max", "1000", "--duration", "4"
    )
    assert code == 0 and "--c-max 1000 N s/m lies below the passive strut_damping = 2000 N s/m" in err
    assert "raise --c-max" in err


def test_simulate_prints_the_band_table_it_wrote(capsys, tmp_path):
    scenario = tmp_path / "case.toml"
    scenario.write_text("[model]\nname = 'lfm'\n[run]\nduration_s = 4\n")
    code, out, _ = run(capsys, "simulate", str(scenario), "--out", str(tmp_path / "o"))
    metrics = json.loads((tmp_path / "o" / "metrics.json").read_text())
    row = next(line for line in out.splitlines() if line.startswith("body_acc 0-20"))
    assert code == 0 and "time domain" in out.splitlines()[0]
    assert float(row.split()[3]) == pytest.approx(metrics["bands"]["0-20"]["body_acc"], rel=1e-5)


def test_pareto_writes_the_front_and_the_band_weight_lowers_the_high_band(capsys, tmp_path):
    out = tmp_path / "front"
    argv = ["pareto", "--hf-weights", "0,100", "--duration", "6", "--figures", "none", "--out", str(out)]
    code, printed, _ = run(capsys, *argv)
    assert code == 0 and "body_acc 50-500" in printed
    data = json.loads((out / "pareto.json").read_text())
    points = {(p["controller"], p["hf_weight"]): p for p in data["points"]}
    assert set(points) == {("lqr", 0.0), ("lqr", 100.0), ("lqg", 0.0), ("lqg", 100.0)}
    for controller in ("lqr", "lqg"):
        assert points[(controller, 100.0)]["body_acc 50-500"] < points[(controller, 0.0)]["body_acc 50-500"]
    assert (out / "pareto.csv").read_text().startswith("controller,hf_weight,")
    assert (out / "pareto_front.png").stat().st_size > 10_000 and (out / "report.html").exists()


def test_bands_gives_the_lqg_analytic_counterpart(capsys):
    code, out, _ = run(capsys, "bands", "--model", "hfm-rb", "--controller", "lqr,lqg", "--method", "analytic")
    assert code == 0 and "Kalman-Bucy" in out and "lqg" in out


def test_semiactive_study_shows_what_switching_adds_and_the_valve_removes(capsys, tmp_path):
    out = tmp_path / "switching"
    argv = ["semiactive-study", "--laws", "skyhook", "--commands", "on-off,continuous", "--valve-ms", "0,10"]
    code, printed, _ = run(capsys, *argv, "--duration", "12", "--figures", "none", "--out", str(out))
    assert code == 0 and "Damper force 50-500 Hz" in printed
    runs = json.loads((out / "switching.json").read_text())["runs"]
    assert set(runs) == {"passive", "lqr"} | {f"skyhook {c} {t} ms" for c in ("on-off", "continuous") for t in (0, 10)}
    force = {k: v["damper_force 50-500"] for k, v in runs.items()}
    assert force["skyhook on-off 0 ms"] > 1.5 * force["passive"]  # abrupt switching adds 50-500 Hz force
    assert force["skyhook on-off 10 ms"] < 0.7 * force["skyhook on-off 0 ms"]  # the valve takes it out
    assert runs["passive"]["coherence 50-500"] > 0.99 > runs["skyhook on-off 0 ms"]["coherence 50-500"]
    assert (out / "switching_spectra.png").exists() and (out / "switching.csv").exists()


def test_building_the_parser_imports_no_numpy():
    """--help and usage errors stay fast (< 0.3 s): no command's flags may pull in numpy at parser build."""
    code = "import sys, quartercar.cli as c; c.build_parser(); print('numpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_speeds_as_people_type_them(capsys):
    values = {}
    for speed in ("50km/h", "13.8889", "13.8889 m/s", "31.0686mph"):
        code, out, err = run(capsys, "bands", "--model", "lfm", "--speed", speed, "--format", "json")
        assert code == 0 and err == "", (speed, err)
        values[speed] = json.loads(out)["bands"]["0-20"]["body_acc"]
    for speed, value in values.items():
        assert value == pytest.approx(values["50km/h"], rel=1e-4), speed
    code, _, err = run(capsys, "bands", "--model", "lfm", "--speed", "50")
    speed = [line for line in err.splitlines() if "warning" in line and "dynamic tire load" not in line]
    assert code == 0 and "50 m/s = 180 km/h" in err and "'50km/h'" in err and len(speed) == 1
    code, _, err = run(capsys, "bands", "--model", "lfm", "--speed", "50 knots")
    assert code == 2 and "unknown unit of a speed in '50 knots'" in err and "km/h" in err


def test_a_spring_in_the_wrong_unit_warns_with_the_users_own_value(capsys, tmp_path):
    vehicle = tmp_path / "car.toml"
    vehicle.write_text('base = "c-class"\n[parameters]\nsuspension_stiffness = 19\n')
    code, _, err = run(capsys, "modal", "--model", "lfm", "--parameters", str(vehicle))
    assert code == 0 and "19 N/mm written as N/m? 19 N/mm = 19000 N/m" in err
    vehicle.write_text('base = "c-class"\n[parameters]\nsuspension_stiffness = "19 N/mm"\n')
    code, out, err = run(capsys, "modal", "--model", "lfm", "--parameters", str(vehicle), "--format", "json")
    assert code == 0 and "outside the range" not in err


def test_noise_writes_levels_and_rnc_potential(capsys, tmp_path):
    from quartercar.acoustics import EXAMPLE_NTF

    out = tmp_path / "ear"
    code, stdout, _ = run(
        capsys,
        "noise",
        "--model",
        "hfm-rb",
        "--ntf",
        str(EXAMPLE_NTF),
        "--controller",
        "passive,lqr",
        "--out",
        str(out),
    )
    assert code == 0 and "dB(A) at the ear" in stdout
    data = json.loads((out / "noise.json").read_text())
    assert set(data) == {"P-HFM-RB", "A-HFM-RB"} and data["P-HFM-RB"]["units"]["LA_dBA"] == "dB(A)"
    table = pd.read_csv(out / "noise.csv", index_col=0)
    assert table.loc["A-HFM-RB", "LA 0-500 [dB(A)]"] == pytest.approx(data["A-HFM-RB"]["bands"]["0-500"]["LA_dBA"])
    for name in ("noise_third_octaves.csv", "spectrum_P-HFM-RB.csv", "noise_ear.png", "report.html"):
        assert (out / name).is_file(), name
