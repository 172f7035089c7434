"""Shared fixtures of the Python module's tests (run by ctest as the test 'python')."""
import json
import os
import pathlib
import subprocess

import pytest


REPO = pathlib.Path(__file__).resolve().parents[2]


def _cli():
    path = os.environ.get("NRG_CLI") or str(REPO / "build" / "release" / "bin" / "nrg")
    if not os.access(path, os.X_OK):
        pytest.skip(f"no nrg binary at {path} (set NRG_CLI; ctest does)")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the nrg command line with the given arguments; returns its stdout."""
    path = _cli()

    def run(*args):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, check=False)
        assert done.returncode == 0, f"nrg {' '.join(map(str, args))} failed ({done.returncode}): {done.stderr}"
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args, "--json"))


@pytest.fixture(scope="session")
def data_dir():
    """../shared/data, the real meshes; tests that need it skip when it is absent."""
    d = pathlib.Path(os.environ.get("NRG_DATA_DIR") or REPO.parent / "shared" / "data")
    if not d.is_dir():
        pytest.skip(f"the real-mesh folder {d} is absent")
    return d
