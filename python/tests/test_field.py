"""The direction field from Python: the same numbers as the program, analytic truth on the sphere, the
arguments' checks, cancellation."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import dirfield
from conftest import BUNNY, BUNNY_SINK, BUNNY_SOURCE, read_ply_columns, sphere_samples


def disc_option(disc):
    (x, y, z), r = disc
    return f"{x},{y},{z},{r}"


def test_version_is_the_library_version():
    assert dirfield.__version__.count(".") == 2
    assert dirfield.__version__ == dirfield._dirfield.__version__


def test_read_points_gives_the_file_points(bunny):
    points, normals = bunny
    assert points.shape == (37706, 3) and points.dtype == np.float64
    assert normals is None  # an OFF file of vertices only
    lo, hi = points.min(axis=0), points.max(axis=0)
    assert np.all(hi - lo > 0.1) and np.all(np.isfinite(points))


def test_read_points_errors_are_os_errors(tmp_path):
    with pytest.raises(OSError, match="missing"):
        dirfield.read_points(str(tmp_path / "missing.ply"))
    bad = tmp_path / "bad.xyz"
    bad.write_text("1 2 3\n4 five 6\n")
    with pytest.raises(OSError, match="bad.xyz"):
        dirfield.read_points(str(bad))


@pytest.mark.parametrize("guide", ["harmonic", None])
def test_bunny_field_equals_the_program(bunny, cli, tmp_path, guide):
    """The same options give the program's directions to the last bit of the float32 the file stores."""
    points, normals = bunny
    out = tmp_path / "field.ply"
    options = ["--source", disc_option(BUNNY_SOURCE), "--sink", disc_option(BUNNY_SINK)]
    if guide:
        options += ["--guide", guide]
    cli("field", BUNNY, out, *options, "--threads", 2)
    field = dirfield.direction_field(points, normals, sources=[BUNNY_SOURCE], sinks=[BUNNY_SINK], guide=guide,
                                     threads=2)
    file_points, columns = read_ply_columns(out, ["dx", "dy", "dz", "dist", "constrained"] +
                                            (["potential"] if guide else []))
    assert np.array_equal(file_points, points)
    written = np.stack([columns["dx"], columns["dy"], columns["dz"]], axis=1)
    assert written.dtype == np.float32
    assert np.array_equal(field.directions.astype(np.float32), written)
    assert np.array_equal(field.dist.astype(np.float32), columns["dist"])
    assert np.array_equal(field.constrained, columns["constrained"] == 1)
    if guide:
        assert np.array_equal(field.potential.astype(np.float32), columns["potential"])
    assert field.constrained.sum() > 0 and list(field.stage_seconds)[0] == "graph"


def test_sphere_field_from_poles_follows_the_meridians():
    """Source at the north pole, sink at the south: the field is the meridian direction -d/dtheta."""
    p = sphere_samples(20000)
    field = dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.15)], sinks=[((0, 0, -1), 0.15)],
                                     guide="harmonic")
    d = field.directions
    assert d.shape == p.shape and np.allclose(np.linalg.norm(d, axis=1), 1)
    assert np.abs(np.einsum("ij,ij->i", d, p)).max() < 1e-9  # tangent
    south = np.stack([p[:, 0] * p[:, 2], p[:, 1] * p[:, 2], p[:, 2] ** 2 - 1], axis=1)
    away = np.abs(p[:, 2]) < 0.9
    south = south[away] / np.linalg.norm(south[away], axis=1, keepdims=True)
    angle = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", d[away], south), -1, 1)))
    assert np.percentile(angle, 99) < 5
    s = dirfield.find_singularities(field)
    assert len(s) == 2 and s.index_sum == pytest.approx(2) and s.not_at_discontinuities == 0
    assert np.allclose(np.sort(s.positions[:, 2]), [-1, 1], atol=0.1)


def test_layouts_and_dtypes_give_the_same_field():
    p = sphere_samples(3000)
    kwargs = dict(sources=[((0, 0, 1), 0.3)], sinks=[((0, 0, -1), 0.3)], threads=1)
    reference = dirfield.direction_field(p, p, **kwargs).directions
    fortran = np.asfortranarray(p)
    strided = np.zeros((3000, 6))
    strided[:, ::2] = p
    for points in (fortran, strided[:, ::2]):
        assert np.array_equal(dirfield.direction_field(points, points, **kwargs).directions, reference)
    kwargs["threads"] = 2  # the same at any thread count
    assert np.array_equal(dirfield.direction_field(p, p, **kwargs).directions, reference)
    single = p.astype(np.float32)
    d32 = dirfield.direction_field(single, single, **kwargs).directions
    assert d32.dtype == np.float64 and np.degrees(np.arccos(np.clip((d32 * reference).sum(1), -1, 1))).max() < 1


def test_estimated_normals_point_out_on_the_sphere():
    p = sphere_samples(5000)
    n = dirfield.estimate_normals(p)
    assert n.shape == p.shape
    assert np.einsum("ij,ij->i", n, p).min() > np.cos(np.radians(5))
    field = dirfield.direction_field(p, sources=[((0, 0, 1), 0.3)])
    assert np.array_equal(field.normals, n) or np.einsum("ij,ij->i", field.normals, p).min() > 0.99


def test_user_directions_are_kept_unless_free():
    p = sphere_samples(4000)
    east = np.cross([0, 0, 1], p[:2])
    field = dirfield.direction_field(p, p, direction_indices=[0, 1], directions=east, free=[False, True])
    d = field.directions
    assert field.constrained[0] and not field.constrained[1]
    assert np.dot(d[0], east[0] / np.linalg.norm(east[0])) > 1 - 1e-12


def test_bad_arguments_are_value_errors():
    p = sphere_samples(500)
    with pytest.raises(ValueError, match=r"shape \(N, 3\).*\(500, 2\)"):
        dirfield.direction_field(p[:, :2])
    with pytest.raises(ValueError, match="dtype"):
        dirfield.direction_field(p.astype(np.int64))
    bad = p.copy()
    bad[17, 1] = np.nan
    with pytest.raises(ValueError, match="row 17"):
        dirfield.direction_field(bad)
    with pytest.raises(ValueError, match="normals: expected 500 rows"):
        dirfield.direction_field(p, p[:10])
    with pytest.raises(ValueError, match="method"):
        dirfield.direction_field(p, p, method="fastest")
    with pytest.raises(ValueError, match="radius"):
        dirfield.direction_field(p, p, sources=[((0, 0, 1), -1)])
    with pytest.raises(ValueError, match="direction_indices"):
        dirfield.direction_field(p, p, direction_indices=[500], directions=[[1.0, 0, 0]])
    with pytest.raises(ValueError, match="harmonic"):
        dirfield.direction_field(p, p, guide="harmonic")  # no source and sink
    line = np.zeros((6, 3))
    line[:, 0] = np.arange(6)
    with pytest.raises(ValueError, match="tangent plane"):
        dirfield.estimate_normals(line)


def test_a_graph_beyond_the_size_guard_is_a_memory_error():
    """A radius that takes every point as a neighbor: the library's size guard refuses the graph before
    building it, as MemoryError with the library's message."""
    p = sphere_samples(60000)
    with pytest.raises(MemoryError, match="smaller radius"):
        dirfield.direction_field(p, p, radius=10.0)


def test_progress_sees_every_step_and_can_stop_the_call():
    p = sphere_samples(3000)
    seen = []
    dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.3)], progress=lambda step, f: seen.append((step, f)))
    steps = [s for s, _ in seen]
    assert steps[0] == "graph" and "wavefront" in steps and "relaxation" in steps
    assert all(0 <= f <= 1 for _, f in seen)

    class Enough(Exception):
        pass

    def stop(step, fraction):
        if step == "relaxation":
            raise Enough()

    with pytest.raises(Enough):
        dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.3)], passes=1000, progress=stop)


def test_ctrl_c_during_a_million_point_field_raises_keyboard_interrupt_within_a_second():
    """SIGINT sent during the relaxation of 1M points: KeyboardInterrupt soon after, and the module still works."""
    p = sphere_samples(1_000_000)
    sent, started = [], []

    def send():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    def interrupt_when_relaxing(step, fraction):
        if step == "relaxation" and fraction > 0 and not started:
            started.append(threading.Timer(0.3, send))
            started[0].start()

    with pytest.raises(KeyboardInterrupt):
        dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.05)], sinks=[((0, 0, -1), 0.05)], passes=100000,
                                 progress=interrupt_when_relaxing)
    waited = time.monotonic() - sent[0]
    print(f"KeyboardInterrupt {waited:.3f} s after the signal")
    assert waited < 1.0, f"KeyboardInterrupt {waited:.2f} s after the signal"
    small = sphere_samples(2000)
    assert dirfield.direction_field(small, small, sources=[((0, 0, 1), 0.3)]).directions.shape == (2000, 3)


def test_a_graph_built_once_gives_the_fields_of_the_points(bunny):
    """A Graph in place of the points: the same fields as from the points and their normals, to the bit, for
    two sets of options; its neighbor lists are symmetric and in input indices."""
    points, normals = bunny  # the file has no normals: both ways estimate them
    graph = dirfield.neighborhood_graph(points, normals)
    assert len(graph) == len(points) and graph.radius > 0 and graph.mean_neighbors > 6
    assert np.array_equal(graph.points, points)
    assert np.allclose(np.linalg.norm(graph.normals, axis=1), 1, atol=1e-15)
    for options in ({}, {"guide": "harmonic"}):
        on_graph = dirfield.direction_field(graph, sources=[BUNNY_SOURCE], sinks=[BUNNY_SINK], **options)
        on_points = dirfield.direction_field(points, normals, sources=[BUNNY_SOURCE], sinks=[BUNNY_SINK], **options)
        assert np.array_equal(on_graph.directions, on_points.directions)
        assert np.array_equal(on_graph.dist, on_points.dist)
        assert np.array_equal(on_graph.normals, on_points.normals)
    for i in (0, 1234, len(points) - 1):
        around = graph.neighbors(i)
        assert len(around) >= 6 and i not in around
        assert all(i in graph.neighbors(j) for j in around)
    with pytest.raises(ValueError, match="Graph"):
        dirfield.direction_field(graph, graph.normals)
    with pytest.raises(IndexError):
        graph.neighbors(len(points))
