import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("PGDVIO_SOURCE_DIR", Path(__file__).resolve().parents[2]))
CLI = os.environ.get("PGDVIO_CLI", str(SOURCE_DIR / "build/src/app/pgdvio"))


def pgdvio_cli(*args, check=True):
    return subprocess.run([CLI, *map(str, args)], check=check, capture_output=True, text=True)


@pytest.fixture(scope="session")
def office_folder(tmp_path_factory):
    """4 s of the office scene at 320x240, written by `pgdvio simulate`."""
    out = tmp_path_factory.mktemp("sim") / "office"
    pgdvio_cli("simulate", "--scene", SOURCE_DIR / "scenes/office.yaml", "--duration", 4,
               "--width", 320, "--height", 240, "--out", out)
    return out
