"""Shared fixtures: the repository, the embedded recordings, the built CLI and the shared data."""

import os
import pathlib
import shutil

import pytest

SOURCE = pathlib.Path(os.environ.get("REACHCAST_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
EMBEDDED = SOURCE / "data" / "tro2016"


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE


@pytest.fixture(scope="session")
def embedded():
    """The recordings embedded in the repository (data/tro2016)."""
    return EMBEDDED


@pytest.fixture(scope="session")
def pair(embedded):
    """One embedded pair: (active recording path, partner recording path, scene path)."""
    active = sorted((embedded / "human_one").glob("*.csv"))[0]
    prefix = active.name.split("]")[0]
    partner = next((embedded / "human_two").glob(prefix + "*.csv"))
    return active, partner, embedded / "scene.json"


@pytest.fixture(scope="session")
def cli():
    """The reachcast command-line tool of the same build (REACHCAST_CLI)."""
    path = os.environ.get("REACHCAST_CLI") or shutil.which("reachcast")
    if not path:
        pytest.skip("REACHCAST_CLI is not set and reachcast is not on the PATH (run through ctest)")
    return path


@pytest.fixture(scope="session")
def shared_data():
    """The shared recordings (REACHCAST_DATA, default ../shared/data); skipped when absent,
    a failure under CI=true."""
    path = pathlib.Path(os.environ.get("REACHCAST_DATA", SOURCE.parent / "shared" / "data"))
    if not (path / "tro2016").is_dir():
        message = f"shared data not found at {path} (set REACHCAST_DATA)"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return path
