"""Fixtures of the gustmc Python tests: the CLI to compare with and a scratch folder.

GUSTMC_CLI names the gustmc binary (.ci/python.sh sets it); without it the tests look for
build/release/gustmc under the repository root and fail where neither exists, so that a missing
binary cannot pass the bit-identity tests by skipping them.
"""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("GUSTMC_CLI") or str(ROOT / "build" / "release" / "gustmc")
    if not os.access(path, os.X_OK):
        pytest.fail("no gustmc binary at %s (set GUSTMC_CLI)" % path)

    def run(*args, check=True):
        p = subprocess.run([path, *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError("gustmc %s failed (%d):\n%s%s" % (" ".join(map(str, args)),
                                                                  p.returncode, p.stdout, p.stderr))
        return p

    return run
