"""Streamlines and iso-contours from Python, against the sphere's meridians and circles of latitude."""
import numpy as np
import pytest

import dirfield
from conftest import read_ply_columns, sphere_samples

POLES = dict(sources=[((0, 0, 1), 0.1)], sinks=[((0, 0, -1), 0.1)])


@pytest.fixture(scope="module")
def sphere_field():
    p = sphere_samples(20000, seed=5)
    return p, dirfield.direction_field(p, p, guide="harmonic", **POLES)


def test_streamlines_follow_the_meridians_into_the_sink(sphere_field):
    """From colatitude 0.6 at 12 longitudes: each ends in the sink (index 1, sinks after sources), on the
    unit sphere, within h / 4 of its meridian's plane (the library's own test's bound); backward, in the
    source."""
    _, field = sphere_field
    longitude = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    starts = np.stack([np.sin(0.6) * np.cos(longitude), np.sin(0.6) * np.sin(longitude), np.full(12, np.cos(0.6))], axis=1)
    for backward, target in ((False, 1), (True, 0)):
        lines = dirfield.trace_streamlines(field, starts, backward=backward, integrator="rk4")
        assert len(lines) == 12
        for line, phi in zip(lines, longitude):
            assert line.end == "discontinuity" and line.discontinuity == target
            assert np.abs(np.linalg.norm(line.points, axis=1) - 1).max() < 1e-3
            plane = np.array([-np.sin(phi), np.cos(phi), 0])
            assert np.abs(line.points @ plane).max() < field.radius / 4
            assert np.all(np.diff(line.arc_length) > 0) and len(line.normals) == len(line)


def test_a_start_off_the_surface_gives_an_empty_streamline(sphere_field):
    _, field = sphere_field
    (line,) = dirfield.trace_streamlines(field, [[5.0, 5.0, 5.0]])
    assert len(line) == 0 and line.end == "left the surface"


def test_iso_contours_around_the_poles_are_circles_of_latitude(sphere_field):
    _, field = sphere_field
    around = dirfield.iso_contours(field, angles=24, distances=5)
    assert len(around) == 2
    for k, contours in enumerate(around):
        assert len(contours.streamlines) == 24 and len(contours.distances) == 5
        pole_z = 1 if k == 0 else -1
        for pieces in contours.contours:
            assert len(pieces) == 1
            points, closed = pieces[0]
            assert closed and points.shape == (24, 3)
            # Equal distance from the pole: one height, within 0.01 (the library's own test's bound).
            colatitude = np.arccos(np.clip(points[:, 2] * pole_z, -1, 1))
            assert np.ptp(colatitude) < 0.01


def test_tracing_arguments_are_checked(sphere_field):
    _, field = sphere_field
    with pytest.raises(ValueError, match="integrator"):
        dirfield.trace_streamlines(field, [[0, 0, 1]], integrator="midpoint")
    with pytest.raises(ValueError, match="step"):
        dirfield.trace_streamlines(field, [[0, 0, 1]], step=-1.0)
    unconstrained = dirfield.direction_field(sphere_samples(2000), sphere_samples(2000), random_seed=1)
    with pytest.raises(ValueError, match="no source or sink"):
        dirfield.iso_contours(unconstrained)


def test_traced_polar_coordinates_equal_the_program(cli, tmp_path):
    """On 4,000 sphere samples with a source and a sink at the poles, harmonic guidance: `dirfield polar
    --polar-method traced`'s r, theta, t, source and sink to the bit; every point joins source 0 to sink 1."""
    p = sphere_samples(4000, seed=7)
    cloud = tmp_path / "sphere.xyz"
    np.savetxt(cloud, np.hstack([p, p]), fmt="%.17g")
    out = tmp_path / "polar.ply"
    cli("polar", cloud, out, "--source", "0,0,1,0.2", "--sink", "0,0,-1,0.2", "--guide", "harmonic",
        "--polar-method", "traced", "--threads", 2)
    points, normals = dirfield.read_points(str(cloud))
    field = dirfield.direction_field(points, normals, sources=[((0, 0, 1), 0.2)], sinks=[((0, 0, -1), 0.2)],
                                     guide="harmonic", threads=2)
    polar = dirfield.traced_polar_coordinates(field, threads=2)
    _, c = read_ply_columns(out, ["r", "theta", "t", "source", "sink"])
    for name in ("r", "theta", "t", "source", "sink"):
        assert np.array_equal(getattr(polar, name), c[name]), name
    assert np.all(polar.source == 0) and np.all(polar.sink == 1) and polar.without_source == 0
    assert 0 < polar.traced_points < len(points)
