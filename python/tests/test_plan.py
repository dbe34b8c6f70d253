"""gustmc.Plan against the command line: the same bits, the same provenance, the same errors; memory
ownership, caller-provided arrays, Ctrl-C and concurrent calls."""
import gc
import os
import signal
import sys
import threading
import time

import h5py
import numpy as np
import pytest

import gustmc

# A von Karman SoS job and a Dryden filter job with p, q, r, small enough for CI. The realization
# range starts off a granule boundary and is not a multiple of 16, so the engine's partial-granule
# paths are exercised.
SOS_TOML = """
[turbulence]
model = "von-karman"
altitude_ft = 5000.0
probability = 1e-3
[generator]
method = "sos-reinsch"
[run]
components = ["u", "v", "w", "p", "q", "r"]
dx_ft = 4.0
length_ft = 8000.0
seed = 11
[analysis]
enabled = false
"""
DRYDEN_TOML = """
[turbulence]
model = "dryden"
altitude_ft = 2500.0
probability = 1e-3
[generator]
method = "dryden-exact"
rate_method = "differences"
vertical_tail_arm_ft = 60.0
horizontal_tail_arm_ft = 55.0
[run]
components = ["u", "v", "w", "p", "q", "r"]
dx_ft = 2.0
length_ft = 6000.0
seed = 5
[analysis]
enabled = false
"""
RANGE = (37, 90)


def bits(a):
    return np.ascontiguousarray(a).view(np.uint32)


def cli_file(cli, tmp_path, toml, name, extra=()):
    job = tmp_path / (name + ".toml")
    job.write_text(toml)
    out = tmp_path / (name + ".h5")
    cli("run", job, "--realizations", "%d:%d" % RANGE, "-o", out, "--quiet", *extra)
    return job, out


@pytest.mark.parametrize("toml,name", [(SOS_TOML, "sos"), (DRYDEN_TOML, "dryden")])
def test_generate_equals_cli_bit_for_bit(cli, tmp_path, toml, name):
    job, out = cli_file(cli, tmp_path, toml, name)
    plan = gustmc.Plan.from_toml(job)
    h = plan.generate(seed=plan.seed, realizations=range(*RANGE))
    with h5py.File(out, "r") as f:
        assert f.attrs["components"] == "u,v,w,p,q,r"
        for c in plan.components:
            ref = f[c][...]
            assert h[c].shape == ref.shape == (RANGE[1] - RANGE[0], plan.samples)
            assert h[c].dtype == np.float32
            assert np.array_equal(bits(h[c]), bits(ref)), c
    # The comparison can fail: another seed, or the range shifted by one, gives other bits.
    other = plan.generate(seed=plan.seed + 1, realizations=range(*RANGE))
    shifted = plan.generate(seed=plan.seed, realizations=range(RANGE[0] + 1, RANGE[1] + 1))
    with h5py.File(out, "r") as f:
        assert not np.array_equal(bits(other["w"]), bits(f["w"][...]))
        assert not np.array_equal(bits(shifted["w"]), bits(f["w"][...]))
        # ... while the overlap of the shifted range is the same rows.
        assert np.array_equal(bits(shifted["w"][:-1]), bits(f["w"][1:]))


def test_plan_from_kwargs_equals_plan_from_toml(tmp_path):
    a = gustmc.Plan.from_toml(SOS_TOML)
    b = gustmc.Plan(model="von-karman", altitude_ft=5000, probability=1e-3, method="sos-reinsch",
                    components="uvwpqr", dx_ft=4, length_ft=8000, seed=11, loads__model="none",
                    **{"analysis.enabled": False})
    c = gustmc.Plan({"turbulence": {"altitude_ft": 5000.0}, "run.dx_ft": 4.0, "run.length_ft": 8000.0,
                     "run.seed": 11, "analysis": {"enabled": False}})
    ha, hb, hc = (p.generate(realizations=range(0, 20)) for p in (a, b, c))
    for k in a.components:
        assert np.array_equal(bits(ha[k]), bits(hb[k]))
        assert np.array_equal(bits(ha[k]), bits(hc[k]))
    assert a.inputs == b.inputs == c.inputs
    # As the CLI: without a configuration the built-in job (the example 747's loads study), with
    # one (file, text, dict) the keys' own defaults.
    assert gustmc.Plan().inputs["loads.model"] == "example-747"
    assert gustmc.Plan({}).inputs["loads.model"] == "none"
    assert gustmc.Plan.from_toml("[run]\nseed = 1\n").inputs["loads.model"] == "none"


@pytest.mark.parametrize("toml,name", [(SOS_TOML, "sos"), (DRYDEN_TOML, "dryden")])
def test_attributes_are_the_files(cli, tmp_path, toml, name):
    job, out = cli_file(cli, tmp_path, toml, name)
    plan = gustmc.Plan.from_toml(job)
    attrs = plan.attributes_for(realizations=range(*RANGE))
    # What only the file knows: its format and creation time, its chunking and blocks.
    written_after_run = {"format", "format_version", "created_utc", "block_realizations",
                         "chunk_rows", "chunk_columns"}
    with h5py.File(out, "r") as f:
        for path, expected in attrs.items():
            stored = f[path].attrs
            for key, value in expected.items():
                if key == "output.path":  # the file's own name: a plan writes none
                    continue
                if key == "git_commit":  # each build records the commit it was configured at
                    assert value == gustmc._gustmc.git_commit
                    continue
                # Long vectors are datasets of the group in the file (docs/file-format.md).
                got = stored[key] if key in stored else f[path.rstrip("/") + "/" + key][...]
                if isinstance(got, bytes):
                    got = got.decode()
                if isinstance(value, float):
                    assert got == value, (path, key)
                elif isinstance(value, list):
                    assert np.array_equal(np.asarray(got), np.asarray(value)), (path, key)
                else:
                    assert got == value, (path, key)
        root = set(f.attrs) - written_after_run
        assert root == set(attrs["/"]), root ^ set(attrs["/"])
        assert set(f["generator"].attrs) | set(f["generator"]) == set(attrs["/generator"])
    # The plan's own attributes are those of its run: run.seed, run.first_realization + range.
    assert plan.attributes["/"]["seed"] == plan.seed
    assert plan.attributes["/"]["realizations"] == len(plan.realizations)


def test_arrays_own_their_memory_without_copies():
    plan = gustmc.Plan(components="uw", length_ft=4000)
    h = plan.generate(seed=3, realizations=range(0, 40))
    w = h["w"]
    assert type(w.base).__name__ == "PyCapsule"       # NumPy holds the engine's buffer itself
    assert not w.flags.owndata and w.flags.c_contiguous and w.flags.aligned
    view = w[5:9, 100:]
    assert np.shares_memory(w, view) and view.base is w
    assert not np.shares_memory(h["u"], w)
    expected = w.copy()
    del plan, h
    gc.collect()
    assert np.array_equal(bits(w), bits(expected))    # alive after the plan is gone
    w[0, 0] = 1.0                                     # and writable


def test_out_is_filled_in_place():
    plan = gustmc.Plan(components="uvw", length_ft=4000)
    ref = plan.generate(seed=9, realizations=range(10, 60))
    out = {c: np.full((50, plan.samples), np.nan, np.float32) for c in plan.components}
    got = plan.generate(seed=9, realizations=range(10, 60), out=out)
    for c in plan.components:
        assert got[c] is out[c]
        assert np.array_equal(bits(out[c]), bits(ref[c]))
    # Rows of a larger array (a stride between rows) and a sequence in component order.
    big = np.zeros((3, 50, plan.samples + 7), np.float32)
    seq = [big[k, :, 3:3 + plan.samples] for k in range(3)]
    plan.generate(seed=9, realizations=range(10, 60), out=seq)
    for k, c in enumerate(plan.components):
        assert np.array_equal(bits(np.ascontiguousarray(seq[k])), bits(ref[c]))
    assert not big[:, :, :3].any() and not big[:, :, 3 + plan.samples:].any()


def test_bad_out_raises_value_error_naming_out():
    plan = gustmc.Plan(components="uw", length_ft=4000)
    good = lambda: np.empty((8, plan.samples), np.float32)
    cases = [
        [good(), np.empty((8, plan.samples), np.float64)],       # dtype: no silent copy
        [good(), np.empty((8, plan.samples + 1), np.float32)],   # shape
        [good(), np.empty((plan.samples, 8), np.float32).T],     # samples not contiguous
        [good()],                                                # one array missing
    ]
    for out in cases:
        with pytest.raises(ValueError, match="out"):
            plan.generate(realizations=8, out=out)
    with pytest.raises(ValueError, match="out: no array for component"):
        plan.generate(realizations=8, out={"u": good()})


@pytest.mark.parametrize("kwargs,key,text", [
    ({"altitude_ft": 90000}, "turbulence.altitude_ft", "outside [0, 80000]"),
    ({"probability": 0.5}, "turbulence.probability", "2e-1"),
    ({"altitud_ft": 5000}, "altitud_ft", "did you mean 'turbulence.altitude_ft'"),
    ({"method": "sos-fast"}, "generator.method", "sos-reinsch"),
    ({"realizations": 1.5}, "run.realizations", "expected an integer"),
    ({"components": ["u", "x", "w"]}, "run.components", "unknown component 'x'"),
    ({"dx_ft": -1}, "run.dx_ft", ""),
])
def test_bad_keys_raise_value_error_naming_the_key(cli, kwargs, key, text):
    with pytest.raises(ValueError) as e:
        gustmc.Plan(**kwargs)
    assert e.value.key == key
    assert key in str(e.value) and text in str(e.value)
    # The command line says the same.
    (name, value), = kwargs.items()
    full = key if "." in key else name
    v = ",".join(value) if isinstance(value, list) else value
    p = cli("run", "--set", "%s=%s" % (full, v), "-o", os.devnull, check=False)
    assert p.returncode == 2
    assert str(e.value) in p.stderr, (str(e.value), p.stderr)


def test_short_names_and_sections():
    p = gustmc.Plan(model="dryden", method="dryden-exact", loads__model="none", length_ft=4000,
                    components="uvw")
    assert p.inputs["turbulence.model"] == "dryden" and p.inputs["loads.model"] == "none"
    with pytest.raises(ValueError, match="realizations"):
        p.generate(realizations=range(5, 5))


def test_keyboard_interrupt_stops_a_long_call():
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    # The exact SoS with libm and 1,000 terms: slow per sample, short granules (16 x 5,000 samples),
    # so the engine sees the cancel flag soon.
    plan = gustmc.Plan(method="sos-exact-libm", fraction=1e-3, components="w", dx_ft=4,
                       length_ft=2e4)
    t0 = time.perf_counter()
    plan.generate(realizations=16)
    per_16 = time.perf_counter() - t0
    count = 16 * max(8, int(np.ceil(4.0 / max(per_16, 1e-3))))  # a call of ~4 s or more
    out = [np.full((count, plan.samples), np.nan, np.float32)]
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        plan.generate(realizations=count, out=out)
    timer.join()
    # Stopped inside the call: realizations were left ungenerated (a signal after a finished call
    # would raise KeyboardInterrupt too, with every row written).
    untouched = np.isnan(out[0][:, 0]).sum()
    assert untouched > 0, "the call ran to its end"
    # The plan still works afterwards.
    assert plan.generate(realizations=16)["w"].shape == (16, plan.samples)


def test_threads_calling_generate_concurrently_get_the_same_bits():
    plan = gustmc.Plan(components="uvw", length_ft=6000)
    jobs = [(s, range(a, a + 45)) for s in (1, 2) for a in (0, 30, 77)]
    expected = [plan.generate(seed=s, realizations=r) for s, r in jobs]
    results = [None] * len(jobs)
    errors = []

    def work(i):
        try:
            for _ in range(3):
                s, r = jobs[i]
                results[i] = plan.generate(seed=s, realizations=r, threads=2)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    ts = [threading.Thread(target=work, args=(i,)) for i in range(len(jobs))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors, errors
    for got, ref in zip(results, expected):
        for c in plan.components:
            assert np.array_equal(bits(got[c]), bits(ref[c]))


def test_stepper_reproduces_generate_without_allocating():
    plan = gustmc.Plan(model="dryden", method="dryden-exact", components="uvwpqr",
                       altitude_ft=2500, vertical_tail_arm_ft=60, horizontal_tail_arm_ft=55,
                       dt_s=0.02, airspeed_fps=400, duration_s=20)
    n = plan.samples
    ref = plan.generate(seed=11, realizations=range(0, 4))
    st = gustmc.Stepper(plan, seed=11, realizations=range(0, 4))
    assert st.components == plan.components
    first = st.step(400.0, 0.02)
    worst = 0.0
    sw = plan.parameters["sigma_w_fps"]
    for s in range(n):
        g = first if s == 0 else st.step(400.0, 0.02)
        assert g is first                       # the same array every step
        for k, c in enumerate(st.components):
            scale = sw if c in "uvw" else sw / 100
            worst = max(worst, float(np.max(np.abs(g[k] - ref[c][:, s]))) / scale)
    assert worst < 1e-4, worst
    assert st.output["w"].base is first or np.shares_memory(st.output["w"], first)
    v = st.step(520.0, 0.02)                    # airspeed may change every step
    assert np.isfinite(v).all()
    with pytest.raises(ValueError, match="airspeed_fps"):
        st.step(-1.0, 0.02)
    with pytest.raises(ValueError, match="generator.method"):
        gustmc.Stepper(gustmc.Plan(length_ft=4000))


def test_toml_sources_and_their_errors(tmp_path):
    job = tmp_path / "job.toml"
    job.write_text(SOS_TOML)
    a, b, c = gustmc.Plan.from_toml(str(job)), gustmc.Plan.from_toml(job), gustmc.Plan(SOS_TOML)
    assert a.inputs == b.inputs == c.inputs and a.seed == 11
    with pytest.raises(OSError, match="missing.toml"):
        gustmc.Plan.from_toml(str(tmp_path / "missing.toml"))
    with pytest.raises(ValueError, match="<string>"):
        gustmc.Plan("[run]\nseed = = 3\n")
    with pytest.raises(ValueError, match="run.seed"):
        gustmc.Plan.from_toml(SOS_TOML, seed=-1)


def test_keyboard_interrupt_stops_a_run_and_leaves_no_file(tmp_path):
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals reach the main thread only")
    job = dict(method="sos-exact-libm", fraction=1e-3, components="w", dx_ft=4, length_ft=2e4,
               **{"analysis.enabled": False})
    plan = gustmc.Plan(**job)
    t0 = time.perf_counter()
    plan.generate(realizations=16)
    per_16 = time.perf_counter() - t0
    count = 16 * max(8, int(np.ceil(4.0 / max(per_16, 1e-3))))
    out = tmp_path / "interrupted.h5"
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        gustmc.run(output=out, realizations=count, **job)
    timer.join()
    assert not out.exists()
    assert list(tmp_path.iterdir()) == [], list(tmp_path.iterdir())   # no temporary left either
