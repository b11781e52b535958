"""Pictures and PLY files from Python: the program's picture to the byte, and columns read back."""
import filecmp

import numpy as np
import pytest

import dirfield
from conftest import BUNNY, BUNNY_SINK, BUNNY_SOURCE, read_ply_columns, sphere_samples
from test_field import disc_option


def test_render_draws_the_programs_picture(cli, tmp_path):
    """The program's field file drawn by `dirfield render` and by dirfield.render from the same columns:
    the same PNG, byte for byte."""
    if not BUNNY.exists():
        pytest.skip(f"{BUNNY} is missing (scripts/get-data.sh)")
    field_file, theirs, ours = tmp_path / "field.ply", tmp_path / "cli.png", tmp_path / "python.png"
    cli("field", BUNNY, field_file, "--source", disc_option(BUNNY_SOURCE), "--sink", disc_option(BUNNY_SINK), "--passes", 5)
    cli("render", field_file, theirs, "--color-by", "dist", "--view", "30,15", "--size", "300,300")
    points, normals = dirfield.read_points(str(field_file))
    _, c = read_ply_columns(field_file, ["dx", "dy", "dz", "dist"])
    directions = np.stack([c["dx"], c["dy"], c["dz"]], axis=1).astype(np.float64)
    image = dirfield.render(points, normals, values=c["dist"], directions=directions, view=(30, 15), size=(300, 300),
                            path=str(ours))
    assert image.shape == (300, 300, 3) and image.dtype == np.uint8
    assert filecmp.cmp(theirs, ours, shallow=False)
    assert (image != 255).any(axis=2).mean() > 0.2  # the bunny covers part of the picture


def test_render_colors_markers_and_sizes():
    p = sphere_samples(3000)
    red = np.tile(np.array([[255, 0, 0]], dtype=np.uint8), (len(p), 1))
    image = dirfield.render(p, p, colors=red, size=(64, 48))
    assert image.shape == (48, 64, 3)
    covered = (image != 255).any(axis=2)
    assert covered.mean() > 0.3
    assert np.all(image[covered][:, 1] <= image[covered][:, 0])  # shaded red: no more green than red
    with pytest.raises(ValueError, match="uint8"):
        dirfield.render(p, p, colors=red.astype(float))
    with pytest.raises(ValueError, match="one or neither"):
        dirfield.render(p, p, colors=red, values=p[:, 2])
    with pytest.raises(ValueError, match="image size"):
        dirfield.render(p, p, size=(4, 4))


def test_write_ply_columns_read_back(tmp_path):
    p = sphere_samples(1000)
    field = dirfield.direction_field(p, p, sources=[((0, 0, 1), 0.2)], sinks=[((0, 0, -1), 0.2)])
    out = tmp_path / "out.ply"
    label = (p[:, 2] > 0).astype(np.int32)
    dirfield.write_ply(str(out), p, field.normals, directions=field.directions.astype(np.float32), dist=field.dist,
                       constrained=field.constrained, label=label)
    points, c = read_ply_columns(out, ["nx", "ny", "nz", "dx", "dy", "dz", "dist", "constrained", "label"])
    assert np.array_equal(points, p)
    assert np.array_equal(np.stack([c["dx"], c["dy"], c["dz"]], axis=1), field.directions.astype(np.float32))
    assert np.array_equal(c["dist"], field.dist) and c["dist"].dtype == np.float64
    assert np.array_equal(c["constrained"] == 1, field.constrained)
    assert np.array_equal(c["label"], label)
    # The program reads it back as a field.
    read, normals = dirfield.read_points(str(out))
    assert np.allclose(normals, field.normals, atol=1e-7)


def test_write_ply_refuses_what_it_cannot_write(tmp_path):
    p = sphere_samples(100)
    out = tmp_path / "bad.ply"
    with pytest.raises(ValueError, match="PLY has no type"):
        dirfield.write_ply(str(out), p, big=np.arange(100, dtype=np.int64))
    with pytest.raises(ValueError, match="expected 100 values"):
        dirfield.write_ply(str(out), p, short=np.zeros(99))
    values = np.zeros(100)
    values[7] = np.inf
    with pytest.raises(OSError, match="non-finite"):
        dirfield.write_ply(str(out), p, values=values)
    assert not out.exists()
    with pytest.raises(OSError):
        dirfield.write_ply(str(tmp_path / "no" / "such" / "folder.ply"), p)
