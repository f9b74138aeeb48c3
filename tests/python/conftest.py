# pytest fixtures for the vishist module tests: the CLI binary, the shipped and shared data, one session per volume.
import json
import os
import subprocess

import numpy as np
import pytest

import vishist

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NEGHIP = os.path.join(ROOT, "data", "neghip.nhdr")
NEGHIP_TF = os.path.join(ROOT, "data", "neghip.tf.json")
# The datasets folder as the C++ tests find it: $VISHIST_DATA, else the default CTest passes, else ../shared/data.
SHARED = (os.environ.get("VISHIST_DATA") or os.environ.get("VISHIST_SHARED_DATA")
          or os.path.join(ROOT, "..", "shared", "data"))


def cli_binary():
    path = os.environ.get("VISHIST_CLI", os.path.join(ROOT, "build", "vishist"))
    assert os.path.exists(path), "the vishist CLI is not built at " + path
    return path


def run_cli(*args, check=True):
    """Runs the CLI; returns (exit code, stdout, stderr)."""
    p = subprocess.run([cli_binary(), *map(str, args)], capture_output=True, text=True)
    if check:
        assert p.returncode == 0, p.stderr
    return p.returncode, p.stdout, p.stderr


def cli_histogram(volume_args, tmp_path, *args):
    out = tmp_path / "cli.json"
    run_cli("histogram", *volume_args, "--json", out, *args)
    with open(out) as f:
        return json.load(f)


def cli_error(*args):
    """The one-line message the CLI prints for a failing command, without its "vishist: error: " prefix."""
    code, _, err = run_cli(*args, check=False)
    assert code != 0
    lines = [l for l in err.splitlines() if l.startswith("vishist: error: ")]
    assert len(lines) == 1, err
    return lines[0][len("vishist: error: "):]


@pytest.fixture(scope="session")
def neghip_session():
    return vishist.Session(NEGHIP)


def shared(relative):
    path = os.path.join(SHARED, relative)
    # The larger datasets are optional (as the C++ tests labelled `datasets`): reported as skipped without them.
    if not os.path.exists(path):
        pytest.skip("datasets folder not found (" + path + "): set VISHIST_DATA to run this test")
    return path
