"""Paths the Python tests share: the repository, the driver and the shared meshes."""
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def meshes():
    """The repository's own meshes (meshes/)."""
    return ROOT / "meshes"


@pytest.fixture
def shared_mesh():
    """A mesh of LAPDEFORM_MESHES by name; skips with a message when it is absent."""
    def find(name):
        directory = os.environ.get("LAPDEFORM_MESHES", "")
        path = Path(directory) / name
        if not directory or not path.is_file():
            pytest.skip(f"set LAPDEFORM_MESHES to the directory of the shared test meshes ({name})")
        return path
    return find


@pytest.fixture
def driver():
    """The lapdeform driver of the build tree (LAPDEFORM_DRIVER, or build/apps/lapdeform)."""
    path = Path(os.environ.get("LAPDEFORM_DRIVER", ROOT / "build" / "apps" / "lapdeform"))
    if not path.is_file():
        pytest.skip(f"no driver at {path} (build it, or set LAPDEFORM_DRIVER)")
    return path
