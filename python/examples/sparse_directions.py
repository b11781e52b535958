"""A direction field on a scan from a few user directions, drawn with matplotlib.

Reads a point cloud (by default the bunny of the data folder), estimates its normals, directs five points
by hand (the projection of one world axis onto their tangent planes, one of them free to change), lets the
wavefront and relaxation spread them, and draws the field as short strokes over a sample of the points.

    PYTHONPATH=build/release/python python3 python/examples/sparse_directions.py [IN] [OUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dirfield  # noqa: E402


def main():
    data = os.environ.get("DIRFIELD_DATA_DIR", "build/data")
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(data, "meshes", "bunny00.off")
    out = sys.argv[2] if len(sys.argv) > 2 else "sparse_directions.png"
    points, normals = dirfield.read_points(path)
    if normals is None:
        normals = dirfield.estimate_normals(points)

    # Five points spread over the cloud, each given the world's y axis in its tangent plane.
    rng = np.random.default_rng(0)
    chosen = rng.choice(len(points), size=5, replace=False)
    up = np.array([0.0, 1.0, 0.0])
    given = up - np.einsum("ij,j->i", normals[chosen], up)[:, None] * normals[chosen]
    field = dirfield.direction_field(points, normals, direction_indices=chosen, directions=given,
                                     free=[False, False, False, False, True], passes=20)
    singular = dirfield.find_singularities(field)
    print(f"{len(points)} points, h = {field.radius:.4g}, energy {field.energy[-1]:.4g}; "
          f"{len(singular)} singularities (index sum {singular.index_sum:g})")

    # Strokes along the field over a sample of the points, seen from the front (x right, y up).
    shown = rng.choice(len(points), size=min(4000, len(points)), replace=False)
    p, d = points[shown], field.directions[shown]
    length = 0.6 * field.radius
    figure, axes = plt.subplots(figsize=(6, 6))
    axes.quiver(p[:, 0], p[:, 1], d[:, 0] * length, d[:, 1] * length, p[:, 2], angles="xy", scale_units="xy",
                scale=1, width=0.002, headwidth=0, headlength=0, headaxislength=0, cmap="viridis")
    axes.plot(points[chosen, 0], points[chosen, 1], "r.", markersize=10)
    axes.set_aspect("equal")
    axes.set_axis_off()
    figure.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
