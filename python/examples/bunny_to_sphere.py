"""The bunny mapped onto a sphere, drawn with matplotlib.

Reads the bunny (by default the one of the data folder), samples the unit sphere, and maps the bunny onto
it with a source on the head and a sink under the feet going to the sphere's poles (surface_map: by the
two surfaces' harmonic charts). A checkerboard in the sphere's longitude and latitude is carried back onto
the bunny through the map (Map.transfer), and both are drawn side by side: the squares on the bunny are
where the sphere's squares come from.

    PYTHONPATH=build/release/python python3 python/examples/bunny_to_sphere.py [IN] [OUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dirfield  # noqa: E402

HEAD = ((-0.33, 0.296, 0.13), 0.05)
FEET = ((-0.26, -0.49, 0.0), 0.05)


def sphere_samples(n, seed=0):
    p = np.random.default_rng(seed).normal(size=(n, 3))
    return p / np.linalg.norm(p, axis=1, keepdims=True)


def checkerboard(p, squares=8):
    """0 or 1 per point of the unit sphere: squares of its longitude and latitude."""
    longitude = np.arctan2(p[:, 1], p[:, 0]) + np.pi
    latitude = np.arccos(np.clip(p[:, 2], -1, 1))
    return ((np.floor(longitude / np.pi * squares / 2) + np.floor(latitude / np.pi * squares / 2)) % 2).astype(float)


def front_view(axes, points, normals, value, toward, up, title):
    """The points facing the viewer (who looks along -toward), nearest drawn last."""
    toward, up = np.asarray(toward, float), np.asarray(up, float)
    right = np.cross(up, toward)
    facing = normals @ toward > 0
    p, c = points[facing], value[facing]
    order = np.argsort(p @ toward)
    axes.scatter(p[order] @ right, p[order] @ up, c=c[order], cmap="coolwarm", s=2, linewidths=0)
    axes.set_aspect("equal")
    axes.set_axis_off()
    axes.set_title(title)


def main():
    data = os.environ.get("DIRFIELD_DATA_DIR", "build/data")
    path = sys.argv[1] if len(sys.argv) > 1 else os.path.join(data, "meshes", "bunny00.off")
    out = sys.argv[2] if len(sys.argv) > 2 else "bunny_to_sphere.png"
    bunny, normals = dirfield.read_points(path)
    sphere = sphere_samples(20000)
    poles = 0.1
    m = dirfield.surface_map(bunny, sphere, normals, sphere, sources_a=[HEAD], sinks_a=[FEET],
                             sources_b=[((0, 0, 1), poles)], sinks_b=[((0, 0, -1), poles)])
    print(f"{len(bunny)} bunny points onto {len(sphere)} sphere points: {len(bunny) - m.unmapped} mapped")
    squares = checkerboard(sphere)
    pulled = m.transfer(squares, mode="nearest", fallback=0.5)

    if normals is None:
        normals = dirfield.estimate_normals(bunny)
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 5))
    front_view(left, bunny, normals, pulled, toward=(0, 0, 1), up=(0, 1, 0), title="bunny")
    front_view(right, sphere, sphere, squares, toward=(0, -1, 0), up=(0, 0, 1), title="sphere")
    figure.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
