"""examples/python/loads_study.py runs, checks its own answer and draws its figure."""
import pathlib
import runpy
import sys

import pytest


def test_loads_study(tmp_path, capsys, monkeypatch):
    script = pathlib.Path(__file__).with_name("loads_study.py")
    monkeypatch.setattr(sys, "argv", [str(script), "--realizations", "32", "--out", str(tmp_path)])
    with pytest.raises(SystemExit) as e:
        runpy.run_path(str(script), run_name="__main__")
    out = capsys.readouterr().out
    assert e.value.code == 0, out
    assert "loads_study: OK" in out and "bit for bit: True" in out
    assert "delta_nz" in out
    png = tmp_path / "loads_study_exceedance.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
