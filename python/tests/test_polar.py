"""Harmonic polar coordinates from Python: the program's numbers, and the sphere's longitude."""
import numpy as np
import pytest

import dirfield
from conftest import BUNNY, BUNNY_SINK, BUNNY_SOURCE, read_ply_columns, sphere_samples
from test_field import disc_option


def test_bunny_polar_equals_the_program(bunny, cli, tmp_path):
    points, normals = bunny
    out = tmp_path / "polar.ply"
    cli("polar", BUNNY, out, "--source", disc_option(BUNNY_SOURCE), "--sink", disc_option(BUNNY_SINK), "--threads", 2)
    polar = dirfield.polar_coordinates(points, normals, sources=[BUNNY_SOURCE], sinks=[BUNNY_SINK], threads=2)
    _, c = read_ply_columns(out, ["r", "theta", "t", "dx", "dy", "dz", "dist", "potential"])
    for name in ("r", "theta", "t"):
        assert np.array_equal(getattr(polar, name), c[name]), name
    written = np.stack([c["dx"], c["dy"], c["dz"]], axis=1)
    assert np.array_equal(polar.field.directions.astype(np.float32), written)
    assert np.array_equal(polar.field.dist.astype(np.float32), c["dist"])
    assert np.array_equal(polar.field.potential.astype(np.float32), c["potential"])


def test_sphere_theta_is_the_longitude_and_t_the_share_of_the_area():
    """The accuracy the library states for the harmonic angle (mean 0.25 deg, worst (h / 0.3)^2 rad beyond 0.3
    of the centers) and for t (0.02), on 20k samples of the unit sphere with the poles as source and sink."""
    p = sphere_samples(20000, seed=3)
    polar = dirfield.polar_coordinates(p, p, sources=[((0, 0, 1), 0.1)], sinks=[((0, 0, -1), 0.1)])
    away = np.abs(p[:, 2]) <= np.cos(0.3)
    longitude = np.arctan2(p[:, 1], p[:, 0])
    error = np.abs(np.angle(np.exp(1j * (polar.theta[away] - longitude[away]))))
    assert np.degrees(error.mean()) < 0.25
    assert error.max() < (polar.field.radius / 0.3) ** 2
    assert np.all((polar.t >= 0) & (polar.t <= 1))
    # t is about the share of the area above the point's level: (1 - z) / 2 on the unit sphere.
    assert np.abs(polar.t[away] - (1 - p[away, 2]) / 2).max() < 0.02


def test_polar_needs_one_source_and_one_sink():
    p = sphere_samples(500)
    with pytest.raises(ValueError, match="one source and one sink"):
        dirfield.polar_coordinates(p, p, sources=[((0, 0, 1), 0.3)])
