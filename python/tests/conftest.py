"""Shared fixtures: the formbench binary (FORMBENCH_BIN, set by ctest) and CLI helpers."""

import json
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIXTURES = os.path.join(ROOT, "tests", "policy", "fixtures")


def _binary():
    b = os.environ.get("FORMBENCH_BIN", os.path.join(ROOT, "build", "bin", "formbench"))
    if not os.path.exists(b):
        pytest.skip(f"formbench binary not found at {b} (set FORMBENCH_BIN)")
    return b


class Cli:
    def __init__(self, binary):
        self.binary = binary

    def run(self, *args, check=True):
        p = subprocess.run([self.binary, *map(str, args)], capture_output=True, text=True,
                           timeout=600)
        if check and p.returncode != 0:
            raise AssertionError(f"formbench {' '.join(map(str, args))} exited {p.returncode}: "
                                 f"{p.stderr}")
        return p

    def json(self, *args):
        return json.loads(self.run(*args, "--format", "json").stdout)

    def error(self, *args):
        """The one-line message of a failing command (exit 2), without 'formbench: error: '."""
        p = self.run(*args, check=False)
        assert p.returncode == 2, (p.returncode, p.stderr)
        lines = p.stderr.strip().splitlines()
        assert len(lines) == 1, p.stderr
        prefix = "formbench: error: "
        assert lines[0].startswith(prefix), lines[0]
        return lines[0][len(prefix):]


@pytest.fixture(scope="session")
def cli():
    return Cli(_binary())


@pytest.fixture
def write_json(tmp_path):
    def write(name, obj):
        path = tmp_path / name
        path.write_text(json.dumps(obj))
        return str(path)
    return write


@pytest.fixture(scope="session")
def fixtures():
    return FIXTURES
