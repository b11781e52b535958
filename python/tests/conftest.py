"""Shared fixtures: the data folder, the dirfield program, small synthetic clouds."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

DATA = pathlib.Path(os.environ.get("DIRFIELD_DATA_DIR", pathlib.Path(__file__).parents[2] / "build" / "data"))
BUNNY = DATA / "meshes" / "bunny00.off"
# The discs the program's output hashes use on the bunny.
BUNNY_SOURCE = ((-0.33, 0.296, 0.13), 0.05)
BUNNY_SINK = ((-0.26, -0.49, 0.0), 0.05)


@pytest.fixture(scope="module")
def cli():
    """The dirfield program of the same build, run with a list of arguments."""
    program = os.environ.get("DIRFIELD_CLI")
    if not program:
        pytest.skip("DIRFIELD_CLI is not set (ctest sets it)")

    def run(*args):
        subprocess.run([program, *map(str, args)], check=True, stdout=subprocess.DEVNULL)

    return run


@pytest.fixture(scope="module")
def bunny():
    if not BUNNY.exists():
        pytest.skip(f"{BUNNY} is missing (scripts/get-data.sh)")
    import dirfield

    return dirfield.read_points(str(BUNNY))


def sphere_samples(n, seed=1):
    """n uniform random points on the unit sphere; their normals are the points."""
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    return p


def read_ply_columns(path, names):
    """The named vertex properties of a PLY file, read by meshio (an independent reader)."""
    import meshio

    mesh = meshio.read(str(path))
    return mesh.points, {name: np.asarray(mesh.point_data[name]) for name in names}
