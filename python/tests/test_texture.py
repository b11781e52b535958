"""Texture synthesis from Python: the program's colors, and an exemplar given as an array."""
import numpy as np
import pytest

import dirfield
from conftest import BUNNY, BUNNY_SINK, BUNNY_SOURCE, DATA, read_ply_columns, sphere_samples
from test_field import disc_option

PINE = DATA / "patterns" / "pine.pat"


def test_bunny_texture_equals_the_program(bunny, cli, tmp_path):
    if not PINE.exists():
        pytest.skip(f"{PINE} is missing (scripts/get-data.sh)")
    points, normals = bunny
    out = tmp_path / "texture.ply"
    cli("texture", BUNNY, PINE, out, "--source", disc_option(BUNNY_SOURCE), "--sink", disc_option(BUNNY_SINK),
        "--guide", "harmonic", "--neighborhood", 5, "--threads", 2)
    field = dirfield.direction_field(points, normals, sources=[BUNNY_SOURCE], sinks=[BUNNY_SINK], guide="harmonic",
                                     threads=2)
    texture = dirfield.synthesize_texture(field, str(PINE), neighborhood=5, threads=2)
    _, c = read_ply_columns(out, ["red", "green", "blue"])
    # meshio reads PLY's uchar as int8: the same bytes.
    written = np.stack([c["red"], c["green"], c["blue"]], axis=1).view(np.uint8)
    assert texture.colors.dtype == np.uint8 and np.array_equal(texture.colors, written)
    assert len(texture) == len(points) and texture.passes == 3


def test_exemplar_array_colors_come_from_its_pixels():
    """Two colors in vertical stripes: every point gets one of them, its source pixel's, and both appear."""
    exemplar = np.zeros((32, 32, 3), dtype=np.uint8)
    exemplar[:, ::8] = exemplar[:, 1::8] = exemplar[:, 2::8] = exemplar[:, 3::8] = (200, 40, 20)
    exemplar[:, 4::8] = exemplar[:, 5::8] = exemplar[:, 6::8] = exemplar[:, 7::8] = (20, 60, 200)
    p = sphere_samples(6000, seed=2)
    field = dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.2)], sinks=[((0, 0, -1), 0.2)], guide="harmonic")
    texture = dirfield.synthesize_texture(field, exemplar)
    flat = exemplar.reshape(-1, 3)
    assert np.array_equal(texture.colors, flat[texture.source])
    assert {tuple(c) for c in np.unique(texture.colors, axis=0)} == {(200, 40, 20), (20, 60, 200)}
    assert np.allclose(np.linalg.norm(texture.axes, axis=1), 1)
    with pytest.raises(ValueError, match="exemplar"):
        dirfield.synthesize_texture(field, exemplar.astype(np.float32))
    with pytest.raises(ValueError, match="neighborhood"):
        dirfield.synthesize_texture(field, exemplar, neighborhood=4)
    with pytest.raises(OSError):
        dirfield.synthesize_texture(field, "/no/such/exemplar.png")
