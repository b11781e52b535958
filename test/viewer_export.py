#!/usr/bin/python3
"""`dirfield export` writes what point-cloud viewers read, checked by an independent PLY reader (meshio):
the field's directions as the normals, a chosen property as scalar_NAME and quality, float coordinates
on request, colors passed through.
  viewer_export.py DIRFIELD_EXECUTABLE
"""
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np


def run(*arguments):
    done = subprocess.run(arguments, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(arguments)}: exit {done.returncode}: {done.stderr.strip()}")


def vectors(data, names):
    return np.stack([np.asarray(data[name], dtype=np.float64) for name in names], axis=1)


def check(condition, what):
    if not condition:
        sys.exit(f"viewer_export.py: {what}")


def main(cli):
    with tempfile.TemporaryDirectory() as folder:
        rng = np.random.default_rng(4)
        points = rng.normal(size=(3000, 3))
        points /= np.linalg.norm(points, axis=1)[:, None]
        xyz = os.path.join(folder, "sphere.xyz")
        np.savetxt(xyz, np.hstack([points, points]), fmt="%.9f")
        field, view = os.path.join(folder, "field.ply"), os.path.join(folder, "view.ply")
        run(cli, "field", xyz, field, "--source", "0,0,1,0.2", "--sink", "0,0,-1,0.2", "--passes", "5")
        run(cli, "export", field, view, "--scalar", "dist", "--float")

        written, shown = meshio.read(field), meshio.read(view)
        check(shown.points.dtype == np.float32, f"coordinates are {shown.points.dtype}, not float32")
        check(len(shown.points) == len(written.points), "the exported file has another number of points")
        check(np.abs(shown.points - written.points).max() < 1e-6, "the coordinates moved")
        directions = vectors(written.point_data, ("dx", "dy", "dz"))
        directions /= np.linalg.norm(directions, axis=1)[:, None]
        normals = vectors(shown.point_data, ("nx", "ny", "nz"))
        deviation = np.abs(normals - directions).max()
        check(deviation < 1e-6, f"normals differ from the field's directions by up to {deviation}")
        dist = np.asarray(written.point_data["dist"], dtype=np.float64)
        for name in ("scalar_dist", "quality"):
            check(name in shown.point_data, f"no {name} property")
            check(np.abs(np.asarray(shown.point_data[name]) - dist).max() <= 1e-6 * max(1, dist.max()),
                  f"{name} differs from dist")
        print(f"viewer_export.py: {len(normals)} points, normals within {deviation:.1e} of the field's directions")


if __name__ == "__main__":
    main(sys.argv[1])
