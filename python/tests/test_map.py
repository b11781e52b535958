"""The map between two surfaces from Python: the program's numbers, and what a map must be on spheres."""
import numpy as np
import pytest

import dirfield
from conftest import BUNNY, BUNNY_SINK, BUNNY_SOURCE, DATA, read_ply_columns, sphere_samples
from test_field import disc_option

SPHERE = DATA / "points_3" / "sphere_20k_normal.xyz"
POLES = dict(sources_b=[((0, 0, 1), 0.1)], sinks_b=[((0, 0, -1), 0.1)])


def test_bunny_onto_a_sphere_equals_the_program(bunny, cli, tmp_path):
    if not SPHERE.exists():
        pytest.skip(f"{SPHERE} is missing (scripts/get-data.sh)")
    points, normals = bunny
    sphere, sphere_normals = dirfield.read_points(str(SPHERE))
    out = tmp_path / "map.ply"
    cli("map", BUNNY, SPHERE, out, "--a-source", disc_option(BUNNY_SOURCE), "--a-sink", disc_option(BUNNY_SINK),
        "--b-source", "0,0,1,0.1", "--b-sink", "0,0,-1,0.1", "--threads", 2)
    m = dirfield.surface_map(points, sphere, normals, sphere_normals, sources_a=[BUNNY_SOURCE], sinks_a=[BUNNY_SINK],
                             threads=2, **POLES)
    _, c = read_ply_columns(out, ["mx", "my", "mz", "mapped", "theta", "t"])
    written = np.stack([c["mx"], c["my"], c["mz"]], axis=1)
    assert np.array_equal(m.image.astype(np.float32), written)
    assert np.array_equal(m.mapped, c["mapped"] == 1)
    assert np.array_equal(m.theta.astype(np.float32), c["theta"])
    assert np.array_equal(m.t.astype(np.float32), c["t"])
    assert m.unmapped == 0


def test_a_sphere_onto_another_sampling_is_near_the_identity():
    """Two samplings of the unit sphere with the same poles: the map is the identity up to the sampling.
    Every point is mapped, onto the sphere, within a few spacings of itself; an (N,) transfer of the second
    sampling's heights reads back the images' heights, and an (N, 3) nearest transfer of its points gives
    the sample nearest each image."""
    a, b = sphere_samples(8000, seed=11), sphere_samples(12000, seed=12)
    poles = dict(sources_a=[((0, 0, 1), 0.15)], sinks_a=[((0, 0, -1), 0.15)],
                 sources_b=[((0, 0, 1), 0.15)], sinks_b=[((0, 0, -1), 0.15)])
    m = dirfield.surface_map(a, b, a, b, **poles)
    assert len(m) == len(a) and m.unmapped == 0 and m.mapped.all()
    assert np.abs(np.linalg.norm(m.image, axis=1) - 1).max() < 0.01
    spacing = np.sqrt(4 * np.pi / len(b))
    assert np.median(np.linalg.norm(m.image - a, axis=1)) < 2 * spacing
    assert np.all(np.einsum("ij,ij->i", m.image_normals, m.image) > 0.99)
    z = m.transfer(b[:, 2])
    assert z.shape == (len(a),) and np.abs(z - m.image[:, 2]).max() < 0.01
    xyz = m.transfer(b, mode="nearest")
    assert xyz.shape == (len(a), 3)
    some = np.arange(0, len(a), 16)
    nearest = np.argmin(((m.image[some, None, :] - b[None, :, :]) ** 2).sum(axis=2), axis=1)
    assert np.array_equal(xyz[some], b[nearest])


def test_map_arguments_are_checked():
    a = sphere_samples(500)
    with pytest.raises(ValueError, match="one source and one sink"):
        dirfield.surface_map(a, a, a, a, sources_a=[((0, 0, 1), 0.3)], **POLES)
    m = dirfield.surface_map(a, a, a, a, sources_a=[((0, 0, 1), 0.3)], sinks_a=[((0, 0, -1), 0.3)],
                             sources_b=[((0, 0, 1), 0.3)], sinks_b=[((0, 0, -1), 0.3)])
    with pytest.raises(ValueError, match="one row per point of the second surface"):
        m.transfer(np.zeros(499))
    with pytest.raises(ValueError, match="mode"):
        m.transfer(np.zeros(500), mode="bilinear")
    with pytest.raises(ValueError, match="not finite"):
        m.transfer(np.full(500, np.nan))


def test_graphs_built_once_give_the_map_and_the_polar_coordinates_of_the_points():
    a, b = sphere_samples(3000, seed=21), sphere_samples(4000, seed=22)
    poles = dict(sources_a=[((0, 0, 1), 0.2)], sinks_a=[((0, 0, -1), 0.2)],
                 sources_b=[((0, 0, 1), 0.2)], sinks_b=[((0, 0, -1), 0.2)])
    graph_a, graph_b = dirfield.neighborhood_graph(a, a), dirfield.neighborhood_graph(b, b)
    on_graphs = dirfield.surface_map(graph_a, graph_b, **poles)
    on_points = dirfield.surface_map(a, b, a, b, **poles)
    assert np.array_equal(on_graphs.image, on_points.image) and np.array_equal(on_graphs.t, on_points.t)
    polar = dirfield.polar_coordinates(graph_a, sources=poles["sources_a"], sinks=poles["sinks_a"])
    assert np.array_equal(polar.theta, dirfield.polar_coordinates(a, a, sources=poles["sources_a"],
                                                                  sinks=poles["sinks_a"]).theta)
    with pytest.raises(ValueError, match="Graph"):
        dirfield.surface_map(graph_a, graph_b, normals_a=a, **poles)


def test_fan_map_equals_the_program(cli, tmp_path):
    """Two sphere samplings, two sources and two sinks on each: `dirfield map --map-method fan`'s images,
    mapped flags, theta and t to the bit, from fields computed as the program computes them."""
    a, b = sphere_samples(3000, seed=31), sphere_samples(4000, seed=32)
    files = []
    for name, p in (("a", a), ("b", b)):
        files.append(tmp_path / f"{name}.xyz")
        np.savetxt(files[-1], np.hstack([p, p]), fmt="%.17g")
    s = 1 / np.sqrt(2)
    sources = [((s, 0, s), 0.2), ((-s, 0, s), 0.2)]
    sinks = [((s, 0, -s), 0.2), ((-s, 0, -s), 0.2)]
    disc = [f"{x:.17g},{y:.17g},{z:.17g},{r}" for (x, y, z), r in sources + sinks]
    out = tmp_path / "map.ply"
    cli("map", files[0], files[1], out, "--map-method", "fan", "--threads", 2,
        *[arg for side in ("a", "b") for k, d in enumerate(disc)
          for arg in (f"--{side}-{'source' if k < 2 else 'sink'}", d)])
    fields = []
    for path in files:
        points, normals = dirfield.read_points(str(path))
        fields.append(dirfield.direction_field(points, normals, sources=sources, sinks=sinks, guide="harmonic",
                                               guide_weight=dirfield.MAP_GUIDE_WEIGHT, threads=2))
    m = dirfield.fan_map(*fields, threads=2)
    _, c = read_ply_columns(out, ["mx", "my", "mz", "mapped", "theta", "t"])
    assert np.array_equal(m.image.astype(np.float32), np.stack([c["mx"], c["my"], c["mz"]], axis=1))
    assert np.array_equal(m.mapped, c["mapped"] == 1)
    assert np.array_equal(m.theta.astype(np.float32), c["theta"]) and np.array_equal(m.t.astype(np.float32), c["t"])
    assert m.unmatched_sources == [] and m.unmapped < len(a) // 10
    mapped = m.mapped
    assert np.abs(np.linalg.norm(m.image[mapped], axis=1) - 1).max() < 0.01
    with pytest.raises(ValueError):
        dirfield.fan_map(fields[0], dirfield.direction_field(b, b, sources=sources[:1], sinks=sinks))
