"""gustmc.run, gustmc.analyze, mil_spec, spectrum, segments: the CLI's jobs and the model layer."""
import h5py
import numpy as np
import pytest

import gustmc

SMALL = dict(components="uvw", dx_ft=4, length_ft=20000, realizations=32, seed=3,
             loads__model="none")


def test_run_writes_the_cli_file_and_returns_the_analysis(cli, tmp_path):
    out = tmp_path / "py.h5"
    r = gustmc.run(output=out, **SMALL)
    assert r["path"] == str(out) and r["realizations"] == 32
    ref = tmp_path / "cli.h5"
    cli("run", "--set", "run.components=u,v,w", "--set", "run.length_ft=20000",
        "--set", "run.realizations=32", "--set", "run.seed=3", "--set", "loads.model=none",
        "-o", ref, "--quiet")
    with h5py.File(out, "r") as a, h5py.File(ref, "r") as b:
        for c in "uvw":
            assert np.array_equal(a[c][...].view(np.uint32), b[c][...].view(np.uint32))
        assert np.array_equal(a["analysis/w/rate_up_per_ft"][...], b["analysis/w/rate_up_per_ft"][...])
    an = r["analysis"]
    w = an["channels"]["w"]
    with h5py.File(ref, "r") as b:
        assert w["sigma_hat"] == b["analysis/w"].attrs["sigma_hat"]
        assert np.array_equal(w["rate_up_per_ft"], b["analysis/w/rate_up_per_ft"][...])
    v = an["airspeed_fps"]
    assert np.allclose(w["rate_up_per_s"], w["rate_up_per_ft"] * v)
    assert np.allclose(w["rate_up_per_hour"], w["rate_up_per_ft"] * v * 3600)
    with pytest.raises(OSError):            # an existing output without force
        gustmc.run(output=out, **SMALL)
    gustmc.run(output=out, force=True, **SMALL)


def test_analyze_returns_arrays_and_tables(tmp_path):
    out = tmp_path / "loads.h5"
    gustmc.run(output=out, components="uvw", dx_ft=4, length_ft=40000, realizations=32, seed=5,
               **{"analysis.enabled": False})
    before = out.read_bytes()
    a = gustmc.analyze(out, levels_sigma=[0, 1, 2, 3])
    assert out.read_bytes() == before, "analyze without output or in_place modified its input"
    assert a["realizations"] == 32 and a["method"] == "sos-reinsch"
    w = a["channels"]["w"]
    assert isinstance(w["psd_hat"], np.ndarray) and w["psd_hat"].size > 10
    assert w["level"].size == 4
    # sigma-hat within its own 95 % interval's reach of the target (32 records of 10 L each).
    assert w["sigma_ci_lo"] < w["sigma_expected"] * 1.1 and w["sigma_ci_hi"] > w["sigma_expected"] * 0.9
    assert np.all(w["rate_up_per_hour"] >= 0)
    assert a["loads"], "the built-in job's loads model is the example 747"
    load = a["loads"][0]
    assert load["output"] == "delta_nz" and load["psd_a_bar"] > 0 and load["mc_a_bar"] > 0
    assert "sigma" in a["table"]
    with h5py.File(out, "r") as f:
        assert "analysis" not in f
    copy = tmp_path / "analysed.h5"
    gustmc.analyze(out, output=copy, levels_sigma=[0, 1, 2, 3])
    assert out.read_bytes() == before
    with h5py.File(copy, "r") as f:
        assert "analysis" in f and f["analysis/w/level"].shape == (4,)
    with pytest.raises(OSError):            # an existing output without force
        gustmc.analyze(out, output=copy)
    gustmc.analyze(out, in_place=True, levels_sigma=[0, 2])
    with h5py.File(out, "r") as f:
        assert f["analysis/w/level"].shape == (2,)
    with pytest.raises(ValueError, match="output"):
        gustmc.analyze(out, output=copy, in_place=True)
    with pytest.raises(ValueError, match="analysis.levels_sigma"):
        gustmc.analyze(out, levels_sigma=[0, 50])
    with pytest.raises(OSError):
        gustmc.analyze(tmp_path / "missing.h5")


def test_mil_spec_matches_the_spec_and_names_bad_keys():
    p = gustmc.mil_spec(altitude_ft=20000, probability=1e-3)
    # MIL-F-8785C above 2,000 ft: L = 1,750 ft (von Karman, 8785C form), isotropic.
    assert p["L_u_ft"] == 2500.0 and p["sigma_u_fps"] == p["sigma_w_fps"]
    d = gustmc.mil_spec(model="dryden", altitude_ft=20000, probability=1e-3)
    assert d["L_u_ft"] == 1750.0 and d["sigma_w_fps"] == p["sigma_w_fps"]
    with pytest.raises(ValueError) as e:
        gustmc.mil_spec(airspeed_fps=0)
    assert e.value.key == "turbulence.airspeed_fps"


def test_spectrum_integrates_to_its_variance():
    omega = np.concatenate([[0.0], np.logspace(-8, 3, 20001)])
    s = gustmc.spectrum(omega, component="w", model="dryden", altitude_ft=5000)
    integral = np.trapz(s["phi"], omega) if hasattr(np, "trapz") else np.trapezoid(s["phi"], omega)
    assert abs(integral / s["variance"] - 1) < 2e-3
    assert s["variance"] == pytest.approx(s["parameters"]["sigma_w_fps"] ** 2, rel=1e-9)
    assert s["phi"].shape == omega.shape
    with pytest.raises(ValueError, match="component"):
        gustmc.spectrum([0.1], component="x")
    with pytest.raises(ValueError, match="omega_rad_per_ft"):
        gustmc.spectrum([-1.0])


def test_segments_carry_equal_power():
    seg = gustmc.segments(components="uw", fraction=0.02, tail_policy="drop-last")
    for c in "uw":
        s = seg[c]
        assert s["terms"] == 49          # 1/f segments, the last one dropped
        assert np.allclose(s["power"], s["total_power"] * 0.02, rtol=1e-9)
        assert np.all(s["omega_lo_rad_per_ft"] < s["omega_centroid_rad_per_ft"])
        assert np.all(s["omega_centroid_rad_per_ft"] < s["omega_hi_rad_per_ft"])
        assert s["generated_variance"] == pytest.approx(s["terms"] * s["amplitude"] ** 2 / 2)
    with pytest.raises(ValueError, match="generator.method"):
        gustmc.segments(model="dryden", method="dryden-exact", components="uw")


def test_help_shows_parameters_and_units():
    import pydoc
    text = pydoc.render_doc(gustmc.Plan.generate, renderer=pydoc.plaintext)
    assert "realization, sample" in text and "KeyboardInterrupt" in text
    assert "altitude_ft" in (gustmc.Plan.__doc__ or "")
    assert any(k[0] == "turbulence.altitude_ft" and "[ft]" in k[3] for k in gustmc.config_keys())
    assert "[turbulence]" in gustmc.default_config()


def test_stubs_match_the_module():
    import ast
    import pathlib
    stub = pathlib.Path(gustmc.__file__).with_name("_gustmc.pyi")
    tree = ast.parse(stub.read_text())
    top = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public = {n for n in dir(gustmc._gustmc) if not n.startswith("_") and callable(getattr(gustmc._gustmc, n))}
    assert top == public, top ^ public
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        members = {f.name for f in cls.body if isinstance(f, ast.FunctionDef) and not f.name.startswith("_")}
        real = {m for m in dir(getattr(gustmc._gustmc, cls.name)) if not m.startswith("_")}
        assert members == real, (cls.name, members ^ real)
    assert pathlib.Path(gustmc.__file__).with_name("py.typed").exists()


def test_readme_snippet_runs(tmp_path, monkeypatch):
    import pathlib
    import re
    readme = (pathlib.Path(__file__).resolve().parents[2] / "README.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "gustmc.Plan" in b)
    gustmc.run(output=tmp_path / "study.h5", components="uvw", realizations=8, length_ft=40000)
    monkeypatch.chdir(tmp_path)
    env = {}
    exec(compile(block, "README.md", "exec"), env)
    assert env["h"]["w"].shape == (256, 25000) and env["a"]["output"] == "delta_nz"
