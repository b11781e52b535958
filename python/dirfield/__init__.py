"""dirfield: smooth tangent direction fields over point clouds (Alexa, Klug, Stoll 2003).

Points and vectors are (N, 3) numpy arrays (float64 or float32, any memory layout); results are new numpy
arrays in the order of the input points. Long calls release the GIL, take ``threads=`` and ``progress=``,
and raise KeyboardInterrupt on Ctrl-C.

    points, normals = dirfield.read_points("bunny.ply")
    field = dirfield.direction_field(points, normals, sources=[((0, 0, 1), 0.1)], sinks=[((0, 0, -1), 0.1)],
                                     guide="harmonic")
    field.directions            # (N, 3) unit tangent directions
    dirfield.find_singularities(field).positions
"""
from ._dirfield import (
    MAP_GUIDE_WEIGHT,
    Field,
    Graph,
    Iso_contours,
    Map,
    Polar,
    Singularities,
    Streamline,
    Texture,
    Traced_polar,
    __version__,
    direction_field,
    estimate_normals,
    fan_map,
    find_singularities,
    iso_contours,
    neighborhood_graph,
    polar_coordinates,
    read_points,
    render,
    surface_map,
    synthesize_texture,
    trace_streamlines,
    traced_polar_coordinates,
    write_ply,
)

__all__ = [
    "MAP_GUIDE_WEIGHT",
    "Field",
    "Graph",
    "Iso_contours",
    "Map",
    "Polar",
    "Singularities",
    "Streamline",
    "Texture",
    "Traced_polar",
    "__version__",
    "direction_field",
    "estimate_normals",
    "fan_map",
    "find_singularities",
    "iso_contours",
    "neighborhood_graph",
    "polar_coordinates",
    "read_points",
    "render",
    "surface_map",
    "synthesize_texture",
    "trace_streamlines",
    "traced_polar_coordinates",
    "write_ply",
]
