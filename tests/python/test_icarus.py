"""The icarus Python module (docs/python.md): the command line's numbers, as arrays.

Run by CTest (Python.pytest) with PYTHONPATH at the build's python/ folder.
"""
import json
import os
import subprocess
import tempfile

import numpy as np
import pytest

import icarus

SRC = os.environ.get("ICARUS_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.environ.get("ICARUS_BINARY", os.path.join(SRC, "build", "bin", "icarus"))


def src(p):
    return os.path.join(SRC, p)


def test_a_run_is_the_command_lines_run():
    """The same case gives the same numbers as `icarus sim`: summary and curves."""
    case = icarus.load_case(src("configs/cases/sled-300kt.yaml"))
    run = icarus.simulate(case)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run")
        subprocess.run([BIN, "sim", src("configs/cases/sled-300kt.yaml"), "-q", "-o", out], check=True)
        with open(os.path.join(out, "summary.json")) as f:
            cli = json.load(f)
        with open(os.path.join(out, "trajectory.csv")) as f:
            header = f.readline().strip().split(",")
        table = np.genfromtxt(os.path.join(out, "trajectory.csv"), delimiter=",", skip_header=1)
    assert run.summary["dri"] == cli["dri"]
    assert run.summary["events"] == cli["events"]
    assert run.summary["peak_acceleration_cg_body_axes"] == cli["peak_acceleration_cg_body_axes"]
    assert len(run) == table.shape[0]
    names = [h.split("[")[0] for h in header]
    assert names == run.channels
    for name in ("t", "seat.az", "man.q", "line.riser_right.tension"):
        col = table[:, names.index(name)]
        mine = run[name]
        both = np.isfinite(col)
        assert np.array_equal(both, np.isfinite(mine)), name
        # the CSV keeps 10 significant digits
        assert np.allclose(mine[both], col[both], rtol=1e-9, atol=1e-12), name
    assert run.units["seat.az"] == "g" and run.units["t"] == "s"
    assert [e for e, _ in run.events][:2] == ["catapult_ignition", "catapult_unlock"]


def test_parameters_change_the_run_and_bad_ones_are_refused():
    """A stronger catapult loads the spine more (DRI); unknown or unbound names are errors."""
    case = icarus.load_case(src("configs/cases/sled-300kt.yaml"))
    nominal = icarus.simulate(case, end_time_s=1.0)
    harder = icarus.simulate(case, {"T_C_scale": 1.05}, end_time_s=1.0)
    assert harder.summary["dri"]["seat_man"] > nominal.summary["dri"]["seat_man"]
    assert float(np.nanmax(harder["seat.az"])) == pytest.approx(np.nanmax(harder["seat.az"]))
    assert case.parameters()["T_C_scale"] == 1.0
    assert "t_deploy" not in case.parameters()  # the seat does not bind it
    with pytest.raises(KeyError):
        icarus.simulate(case, {"no_such": 1.0})
    with pytest.raises(ValueError, match="does not bind t_deploy"):
        icarus.simulate(case, {"t_deploy": 1.0})
    with pytest.raises(ValueError, match="outside its range"):
        icarus.simulate(case, {"k_RC": -5.0})
    with pytest.raises(ValueError, match=r"drop-c9-campaign.yaml:\d+:\d+: schema"):
        icarus.load_case(src("configs/fits/drop-c9-campaign.yaml"))
    with pytest.raises(KeyError):
        nominal["no.channel"]
    assert any(p["id"] == "k_RC" for p in icarus.parameters())


def test_a_drop_gives_its_payload_rates_as_arrays():
    """What a gyro's |omega| is compared with: the payload's total rate, from the arrays."""
    run = icarus.simulate(icarus.load_case(src("configs/cases/drop-test-c9-release.yaml")), rate_hz=50)
    w = np.sqrt(run["payload.p"] ** 2 + run["payload.q"] ** 2 + run["payload.r"] ** 2)
    t = run.t
    assert t[1] - t[0] == pytest.approx(0.02)
    stretch = dict(run.events)["canopy.line_stretch"]
    after = w[t >= stretch]
    assert np.all(np.isfinite(after))
    assert 20.0 < np.max(after) < 400.0  # a snatch, not a spin (docs P-9)


def test_a_fit_returns_fit_json():
    """The README's first fit, from its spec: the truth back, the fit adequate."""
    fj = icarus.fit(src("configs/fits/sled-300kt-catapult.yaml"), threads=2)
    assert fj["schema"] == "icarus-fit-result/1"
    assert 0.9 < fj["uncertainty"]["s2"] < 1.1
    est = {p["id"]: p for p in fj["parameters"]}
    # the record's truth (testdata/regenerate.sh) inside each interval
    for pid, truth in {"T_C_scale": 1.03, "T_R_scale": 0.96, "F_ADART": 560.0, "CF_S_scale": 1.05,
                       "k_DC": 46.0, "k_SDC": 850.0}.items():
        lo, hi = est[pid]["ci95"]
        assert lo <= truth <= hi, (pid, est[pid]["estimate"], lo, hi)
    assert fj["adequacy"]["chi_square"]["passes"] is True


def test_a_bootstrap_spec_is_sent_to_the_command_line(tmp_path):
    """The module gives the classic, Newey-West and automatic intervals; a bootstrap spec is refused before any work."""
    with open(src("configs/fits/sled-300kt-catapult.yaml")) as f:
        text = f.read().replace("../../testdata/", src("testdata") + "/")
    spec = tmp_path / "boot.yaml"
    spec.write_text(text + "\nuncertainty: {method: bootstrap}\n")
    with pytest.raises(ValueError, match="bootstrap: run it with icarus fit"):
        icarus.fit(str(spec))


def test_a_fit_takes_set_as_the_command_line_does():
    """set= is `icarus fit --set`: the case's value there (fit.json's nominal), refused when unknown, out of range or bound by no test."""
    spec = src("configs/fits/sled-300kt-catapult.yaml")
    with pytest.raises(KeyError, match="is not a model parameter"):
        icarus.fit(spec, set={"k_XYZ": 1.0})
    with pytest.raises(ValueError, match="outside its range"):
        icarus.fit(spec, set={"T_C_scale": -1.0})
    with pytest.raises(ValueError, match="no test's system binds it"):
        icarus.fit(spec, set={"m_P_scale": 1.1})
    fj = icarus.fit(spec, threads=2, set={"k_DC": 46.0})
    est = {p["id"]: p for p in fj["parameters"]}
    assert est["k_DC"]["nominal"] == 46.0
    lo, hi = est["k_DC"]["ci95"]
    assert lo <= 46.0 <= hi


def test_a_run_takes_a_validated_case_as_sim_params_does(tmp_path):
    """validated= is `icarus sim --params`: the case's accepted values under params, the command line's numbers."""
    case = icarus.load_case(src("configs/cases/drop-test-c9.yaml"))
    folder = src("configs/validated/drop-test-c9")
    run = icarus.simulate(case, validated=folder)
    out = tmp_path / "run"
    subprocess.run([BIN, "sim", src("configs/cases/drop-test-c9.yaml"), "--params", folder, "-q", "-o", str(out)],
                   check=True)
    with open(out / "summary.json") as f:
        cli = json.load(f)
    assert run.summary["parameters"] == cli["parameters"]
    assert abs(run.summary["parameters"]["k_RC"] - 134.97494619586499) < 1e-9
    assert run.summary["events"] == cli["events"]
    # params go on top of the validated values
    on_top = icarus.simulate(case, {"k_RC": 150.0}, validated=folder)
    assert on_top.summary["parameters"]["k_RC"] == 150.0
    assert on_top.summary["parameters"]["n"] == cli["parameters"]["n"]
    with pytest.raises(ValueError, match="validated.yaml"):
        icarus.simulate(case, validated=str(tmp_path))


def test_a_fit_takes_a_validated_case_and_profiles_as_the_command_line_does(tmp_path):
    """validated= is `icarus fit --params` (the values the spec does not fit held, their covariance carried), and the
    spec's profiles come back: fit.json's estimates, intervals and profiles as the command line writes them."""
    spec = tmp_path / "stage2.yaml"
    spec.write_text("schema: icarus-fit/1\nname: stage2\ntests:\n  - record: " + src("testdata/records/drop-test-c9") +
                    "\nparameters:\n  - {id: k_SRC, lower: 100, upper: 1000, scale: 10}\n"
                    "channels:\n  default: {window_s: [0.0, 3.0]}\nprofiles: [k_SRC]\n")
    folder = src("configs/validated/drop-test-c9")
    fj = icarus.fit(str(spec), threads=2, validated=folder)
    out = tmp_path / "fit"
    subprocess.run([BIN, "fit", str(spec), "--params", folder, "-q", "-o", str(out), "--threads", "2"], check=True)
    with open(out / "fit.json") as f:
        cli = json.load(f)
    assert fj["parameters"][0]["estimate"] == pytest.approx(cli["parameters"][0]["estimate"], rel=1e-12)
    assert fj["parameters"][0]["ci95"] == pytest.approx(cli["parameters"][0]["ci95"], rel=1e-9)
    assert fj["held_covariance"]["parameters"] == cli["held_covariance"]["parameters"]
    assert {h["id"] for h in fj["fixed"] if h["why"].startswith("--params")} == {"k_RC", "n"}
    assert len(fj["profiles"]) == 1 and fj["profiles"][0]["id"] == "k_SRC"
    assert fj["profiles"][0]["ci95"] == pytest.approx(cli["profiles"][0]["ci95"], rel=1e-9)
    # the carried covariance widens k_SRC's interval over the fit without it
    alone = icarus.fit(str(spec), threads=2, set={"k_RC": 134.97494619586499, "n": 2.0012435180191357})
    lo, hi = fj["parameters"][0]["ci95"]
    lo0, hi0 = alone["parameters"][0]["ci95"]
    assert hi - lo > hi0 - lo0


def test_a_run_takes_a_fit_folder_as_sim_params_does(tmp_path):
    """validated= a fit folder (no validated.yaml): its estimates, as `icarus sim --params` of the folder reads them."""
    fit = tmp_path / "fit"
    subprocess.run([BIN, "fit", src("configs/fits/sled-300kt-catapult.yaml"), "-q", "--threads", "2", "-o", str(fit)],
                   check=True)
    with open(fit / "fit.json") as f:
        fj = json.load(f)
    case = icarus.load_case(src("configs/cases/sled-300kt.yaml"))
    run = icarus.simulate(case, validated=str(fit), end_time_s=0.5)
    for p in fj["parameters"]:
        if p["test"] is None:  # a shared model parameter: the run's value is the estimate
            assert run.summary["parameters"][p["id"]] == p["estimate"], p["id"]
