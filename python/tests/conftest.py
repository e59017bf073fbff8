"""Shared fixtures: the repository, the shipped specs and the built CLI binary.

The CLI comparisons call ``target/release/gimbalgen`` (or ``$GIMBALGEN_CLI``); without it
they are skipped, saying so, unless ``GIMBALGEN_CLI`` is set (as ``.ci/run`` sets it), when a
missing binary is a failure."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SPECS = sorted((ROOT / "model-spec" / "models").glob("*.json"))


def cli_path():
    given = os.environ.get("GIMBALGEN_CLI")
    if given:
        path = pathlib.Path(given)
        assert path.exists(), f"GIMBALGEN_CLI={given} does not exist"
        return path
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    path = target / "release" / "gimbalgen"
    if not path.exists():
        pytest.skip(f"no CLI binary at {path} (cargo build --release -p gimbalgen)")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with these arguments; returns its standard output."""
    path = cli_path()

    def run(*args, cwd=None):
        done = subprocess.run(
            [str(path), *map(str, args)], capture_output=True, text=True, cwd=cwd
        )
        assert done.returncode == 0, f"gimbalgen {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    return lambda *args: json.loads(cli(*args))
