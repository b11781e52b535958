#!/usr/bin/env python3
"""Writes doc/results.md from the benchmarks' JSON lines (build/bench/results.jsonl, written by
scripts/bench.sh). Every figure in the document comes from those lines; statements about tests give the
bounds the named test asserts (read from test/*.cpp), which `-s` prints the measured values of. A section
whose benchmark lines are missing says so in one line, with the command that measures it.

    python3 scripts/results.py [--results FILE] [--output FILE] [--scaling FILE]

Standard library only.
"""

import argparse
import json
import math
import os
import platform
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = "build/release/benchmark/"
TESTS = "build/release/test/dirfield_tests"


# ---------------------------------------------------------------------------------------------------------
# Number formats


def sig(x, digits=3):
    """x to `digits` significant digits, without exponent, thousands separated by commas."""
    if x is None:
        return "n/a"
    x = float(x)
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return "n/a"
    magnitude = math.floor(math.log10(abs(x)))
    decimals = digits - 1 - magnitude
    rounded = round(x, decimals)
    if rounded != 0 and math.floor(math.log10(abs(rounded))) > magnitude:  # 9.996 -> 10.0
        decimals -= 1
        rounded = round(x, decimals)
    return f"{rounded:,.{max(decimals, 0)}f}"


def num(x):
    """An input's parameter as given (0.5, 4, 100000)."""
    return "n/a" if x is None else f"{float(x):g}"


def plural(n, one, many=None):
    return f"{count(n)} {one if int(round(float(n))) == 1 else (many or one + 's')}"


def join_and(items):
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def size(bytes_):
    return "n/a" if bytes_ is None else (sig(bytes_ / 1e9) + " GB" if bytes_ >= 1e9 else sig(bytes_ / 1e6) + " MB")


def secs(x):
    return "n/a" if x is None else sig(x) + " s"


def ratio(x, decimals=2):
    return "n/a" if x is None else f"{float(x):.{decimals}f}"


def times(x):
    return "n/a" if x is None else f"{float(x):.1f}x"


def count(x):
    return "n/a" if x is None else f"{int(round(float(x))):,}"


def percent(x, digits=3):
    return "n/a" if x is None else sig(100 * float(x), digits) + "%"


def per_point(x):
    return "n/a" if x is None else sig(x) + " B/point"


def points_name(n):
    """10000 -> 10k, 1000000 -> 1M, 37706 -> 37,706."""
    n = int(round(float(n)))
    if n >= 1000000 and n % 1000000 == 0:
        return f"{n // 1000000}M"
    if n >= 1000 and n % 1000 == 0:
        return f"{n // 1000}k"
    return f"{n:,}"


def span(values, fmt):
    """'a to b' of the values (or the one value)."""
    values = [v for v in values if v is not None]
    if not values:
        return "n/a"
    low, high = min(values), max(values)
    return fmt(low) if fmt(low) == fmt(high) else f"{fmt(low)} to {fmt(high)}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for row in rows:
        out.append("| " + " | ".join(str(c) for c in row) + " |")
    return "\n".join(out)


def missing(command, lead=None):
    """The one line of a section (or of a part, `lead`) whose benchmark lines are missing."""
    text = f"not measured in this run: run `{command}`."
    return f"{lead}: {text}" if lead else text[0].upper() + text[1:]


# ---------------------------------------------------------------------------------------------------------
# The benchmarks' lines


class Results:
    def __init__(self, lines):
        self.lines = lines

    def bench(self, name):
        return [r for r in self.lines if r.get("benchmark") == name]

    # The corpus benchmarks print no "benchmark" field: their lines are told apart by their keys.
    def corpus_shapes(self):
        return [r for r in self.lines if "benchmark" not in r and "genus" in r and "shape" in r]

    def corpus_summary(self):
        found = [r for r in self.lines if "benchmark" not in r and "shapes" in r and "runs" not in r]
        return found[-1] if found else None

    def corpus_speed(self):
        return [r for r in self.lines if "benchmark" not in r and "speed" in r]

    def corpus_fields_runs(self):
        return [r for r in self.lines if "benchmark" not in r and "placement" in r]

    def corpus_fields_summary(self):
        found = [r for r in self.lines if "benchmark" not in r and "shapes" in r and "runs" in r]
        return found[-1] if found else None

    def machines(self):
        seen = []
        for r in self.lines:
            m = r.get("machine")
            if m and m not in seen:
                seen.append(m)
        return seen


def read_results(path):
    lines = []
    with open(path, encoding="utf-8") as f:
        for number, text in enumerate(f, 1):
            text = text.strip()
            if not text.startswith("{"):
                continue
            try:
                lines.append(json.loads(text))
            except json.JSONDecodeError as e:
                print(f"results.py: {path}:{number}: not JSON ({e}); line skipped", file=sys.stderr)
    return Results(lines)


# ---------------------------------------------------------------------------------------------------------
# The machine


def read_first(path, prefix):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith(prefix):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def machine_description(results):
    parts = []
    models = results.machines()
    model = ", ".join(models) if models else read_first("/proc/cpuinfo", "model name")
    parts.append(model or platform.processor() or "an unnamed processor")
    cores = os.cpu_count()
    if cores:
        parts.append(f"{cores} logical {'core' if cores == 1 else 'cores'}")
    memory = read_first("/proc/meminfo", "MemTotal")
    if memory and memory.split()[0].isdigit():
        parts.append(f"{int(memory.split()[0]) / 1024 ** 2:.0f} GB memory")
    system = None
    try:
        with open("/etc/os-release", encoding="utf-8") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    system = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    if system:
        parts.append(system)
    return ", ".join(parts)


def compiler_description():
    """The C++ compiler of the Release build (build/release/CMakeCache.txt), with its version."""
    cache = os.path.join(ROOT, "build/release/CMakeCache.txt")
    compiler = build_type = None
    try:
        with open(cache, encoding="utf-8", errors="replace") as f:
            for line in f:
                if line.startswith("CMAKE_CXX_COMPILER:"):
                    compiler = line.split("=", 1)[1].strip()
                elif line.startswith("CMAKE_BUILD_TYPE:"):
                    build_type = line.split("=", 1)[1].strip()
    except OSError:
        return None
    if not compiler:
        return None
    version = os.path.basename(compiler)
    try:
        out = subprocess.run([compiler, "--version"], capture_output=True, text=True, timeout=10).stdout
        if out.strip():
            version = out.splitlines()[0].strip()
    except (OSError, subprocess.SubprocessError):
        pass
    return f"{version}, {build_type or 'Release'} build"


# ---------------------------------------------------------------------------------------------------------
# Sections


def header(results, doc):
    compiler = compiler_description()
    doc.append("# Results")
    doc.append(
        "Generated by `scripts/results.py` from the output of `scripts/bench.sh` (`build/bench/results.jsonl`): "
        "do not edit by hand; run `scripts/bench.sh` to measure and write it again.")
    doc.append(
        f"Measured on {machine_description(results)}"
        + (f"; compiler {compiler}" if compiler else "")
        + ". Benchmarks are in `build/release/benchmark/` and print one JSON object per line; each figure below "
        "names the command that measures it. Tests are Catch2 test cases of `build/release/test/dirfield_tests`, "
        "selected by name or tag; the statements about tests give the bounds each test asserts, and `-s` prints "
        "the measured values. The data (`bunny00.off`, `sphere_20k_normal.xyz`, the hand, CGAL's demo meshes, "
        "GIMP's patterns) come from `scripts/get-data.sh`. Timings use 2 threads unless stated.")
    knn = [r for r in results.bench("graph_build") if r.get("threads") == 2]
    unit = ""
    if knn:
        r = max(knn, key=lambda r: r.get("points", 0))
        unit = (f" In this run the unit over {points_name(r['points'])} unit-sphere samples at k = "
                f"{count(r['cgal_knn_k'])} takes {secs(r['cgal_knn_seconds'])} (`{BENCH}graph_build`).")
    doc.append(
        "Timings on a shared or virtual machine vary from run to run. The benchmarks therefore also time CGAL's "
        "plain `Orthogonal_k_neighbor_search` for every point of the same input, in input order, one thread, "
        "with the graph's mean degree as k, in the same run: the *kNN cost unit*, which stays comparable across "
        "machines." + unit)
    doc.append("The design behind these figures is in [design.md](design.md); the user's view in [manual.md](manual.md).")


def graph_section(results, doc):
    doc.append("## Neighborhood graph")
    lines = results.bench("graph_build")
    if not lines:
        doc.append(missing(BENCH + "graph_build"))
    else:
        doc.append(
            f"`{BENCH}graph_build` (median of 3 builds). Uniform random unit-sphere samples with radius 8/sqrt(n); "
            "the bunny's vertices with the default radius (4 average spacings). The default "
            "radius column builds the same points once more at the library's default radius.")
        rows = []
        for r in lines:
            name = "bunny's vertices" if r["input"] == "bunny" else "sphere " + points_name(r["points"])
            rows.append([name, count(r["points"]), sig(r["mean_neighbors"]), count(r["threads"]),
                         secs(r["build_seconds"]), secs(r["build_seconds_default_radius"]),
                         per_point(r["graph_bytes_per_point"]), per_point(r["peak_rise_bytes_per_point"]),
                         f"{secs(r['cgal_knn_seconds'])} (k = {count(r['cgal_knn_k'])})", ratio(r["build_over_knn"])])
        doc.append(table(["input", "points", "neighbors", "threads", "build", "build at the default radius",
                          "graph memory", "peak rise during the build", "CGAL kNN", "build / kNN"], rows))
    doc.append(
        "The peak rise is the Hilbert sort's and the search cubes' copies of the points beside the lists. The graph "
        "is fast for these reasons: queries run in Hilbert order; the radius search runs in cubes of side h, with no "
        "kd-tree where the cubes serve (a kd-tree, where one is needed, is built in parallel with buckets of 24); "
        "neighbor lists are stored in blocks of fixed size, so the arrays are identical at any thread count; large "
        "arrays ask for transparent huge pages, which are much cheaper to touch first than 4 KiB pages. Neighbor "
        "lists take 16 bits per neighbor where they fit (in Hilbert order nearly every vertex has every neighbor "
        "within 32,767 places; the others keep 32-bit lists). Edge weights take one byte per edge (`Weight8`: "
        "exp(-t) for t = d^2/h^2 in steps of 1/128 up to h, decoded by a table).")
    doc.append(
        f"Exactness, by `{TESTS} \"[graph]\"`: the neighbor lists equal a brute-force radius search on 2k and 30k "
        "random points, on a lattice at spacing h and with a radius tiny against the extent; k-nearest graphs equal "
        "the symmetric union of brute-force k nearest; the arrays are the same at 1 and 2 threads; 16- and 32-bit "
        "lists read back exactly. `\"field: edge weights in one byte, exp(-t) within 2^-8 up to the radius "
        "(Weight8)\"` requires every decoded weight within a relative 2^-8 of exp(-t) up to the radius (t <= 1), "
        "within 6.5% beyond it up to t = 16.8, and decoding to keep the weights' order.")


METHOD_LABELS = {
    "global": "dirfield, `estimate_normals` (jet fitting, global orientation; the default)",
    "mst": "dirfield, `estimate_normals` with `Normal_orientation::mst` (spanning tree)",
    "cgal": "CGAL, `jet_estimate_normals` + `mst_orient_normals`",
}


def normals_section(results, doc):
    doc.append("## Normals")
    shapes = results.corpus_shapes()
    summary = results.corpus_summary()
    command = BENCH + "corpus --orientation all"
    if not shapes:
        doc.append(missing(command))
    else:
        methods = [m for m in ("global", "mst", "cgal") if f"{m}_flipped" in shapes[0]]
        resampled = [r for r in shapes if r["input"] == "resampled"]
        shape_count = summary["shapes"] if summary else len({r["shape"] for r in shapes})
        sampled = (f" and as {count(resampled[0]['points'])} area-uniform samples moved along the normal by Gaussian "
                   "noise (the benchmark's default: 0.05% of the diagonal)") if resampled else ""
        doc.append(
            f"`{command}`: every closed manifold mesh of CGAL's demo data with at least the benchmark's minimum of "
            f"vertices (1,000 by default; {count(shape_count)} shapes), as its vertices{sampled}: "
            f"{count(len(shapes))} point sets. A normal is flipped if it points against the outward truth.")
        rows = []
        for m in methods:
            clean = sum(1 for r in shapes if r.get(f"{m}_flipped") == 0)
            flipped = sum(r.get(f"{m}_flipped", 0) for r in shapes)
            mean_angle = sum(r.get(f"{m}_mean_degrees", 0) for r in shapes) / len(shapes)
            within = sum(r.get(f"{m}_within_10", 0) for r in shapes) / len(shapes)
            seconds = sum(r.get(f"{m}_seconds", 0) for r in shapes)
            rows.append([METHOD_LABELS.get(m, m), f"{count(clean)} of {count(len(shapes))}", count(flipped),
                         sig(mean_angle), percent(within), secs(seconds)])
        doc.append(table(["method", "point sets with no flipped normal", "flipped normals in all",
                          "mean angle to the truth (deg, mean over the sets)",
                          "normal lines within 10 deg of the truth (mean)", "time, all sets"], rows))
        if summary:
            checks = [m for m in methods if f"{m}_flipped" in summary and
                      summary[f"{m}_flipped"] != sum(r.get(f"{m}_flipped", 0) for r in shapes)]
            if checks:
                doc.append("The summary line's totals differ from the sum of the shape lines for "
                           + ", ".join(checks) + ": the results file holds lines of more than one run.")
        worst = sorted((r for r in shapes if r.get(f"{methods[0]}_flipped", 0) > 0),
                       key=lambda r: -r[f"{methods[0]}_flipped"])[:6]
        if worst:
            doc.append(
                "The point sets with the most flipped normals (the default method): "
                + "; ".join(f"{r['shape']} {r['input']}: {count(r[methods[0] + '_flipped'])} of {count(r['points'])}"
                            for r in worst) + ".")
    speed = results.corpus_speed()
    if not speed:
        doc.append(missing(BENCH + "corpus --speed"))
    else:
        doc.append(f"`{BENCH}corpus --speed`: dirfield's normals (default options) against CGAL's jet fitting and "
                   "spanning tree with the same k, on the same points in the same run (median of 3, one run above "
                   "100,000 points).")
        doc.append(table(["input", "points", "dirfield", "CGAL jet + MST", "dirfield / CGAL"],
                         [[r["speed"], count(r["points"]), secs(r["dirfield_seconds"]),
                           secs(r["cgal_jet_mst_seconds"]), ratio(r["ratio"])] for r in speed]))
    doc.append(
        "The flipped normals that remain lie where the sampling cannot resolve the surface: tips and creases finer "
        "than the spacing, parts thinner than it, and coarse meshes whose vertices lie on rings. There the fitted "
        "normal line itself is far off. `benchmark/corpus` reports them per shape.")
    doc.append(
        f"`{TESTS} \"[normals]\"` checks that an analytic sphere gets its exact outward normals (every one within "
        "1 degree), the bunny's vertices and the thin parts of closed meshes all point outward, every component is "
        "oriented outward, and the orientation is the same at 1 and 2 threads.")


def field_label(r):
    if r["input"] == "bunny":
        return "bunny, default radius"
    if "16_neighbors" in r["input"]:
        return f"sphere {points_name(r['points'])}, radius 8/sqrt(n)"
    return f"sphere {points_name(r['points'])}, default radius"


def field_section(results, doc):
    doc.append("## Direction field")
    commands = {r["command"]: r for r in results.bench("commands")}
    whole = commands.get("field 1M")
    if whole:
        doc.append(
            f"**The whole command.** `{BENCH}commands`: `dirfield field` on 1M uniform unit-sphere samples in an "
            "ASCII XYZ file with normals, a source and a sink at the poles (radius 0.1), "
            f"{count(whole.get('threads'))} threads, median of 3: "
            f"{secs(whole['seconds'])} (fastest {secs(whole['min_seconds'])}), {ratio(whole['knn_units'])} times "
            f"CGAL's plain kNN query over the same points (k = 16, one thread, {secs(whole['knn_unit_seconds'])} in "
            "the same run). `dirfield field --report FILE.json` writes each stage's time.")
        stages = [k[len("stage_"):-len("_seconds")] for k in whole if k.startswith("stage_") and k.endswith("_seconds")]
        if stages:
            doc.append("Each stage, from the command's report (median of the 3 runs), in seconds and in kNN units:")
            doc.append(table(["stage"] + [st.replace("_", " ") for st in stages],
                             [["seconds"] + [secs(whole[f"stage_{st}_seconds"]) for st in stages],
                              ["kNN units"] + [ratio(whole[f"stage_{st}_knn_units"], 3) for st in stages]]))
    else:
        doc.append("**The whole command.** " + missing(BENCH + "commands"))
    doc.append(
        f"**Unit sphere.** `{TESTS} \"field: on the unit sphere the wavefront follows the meridians\" -s`: 20k "
        "uniform random samples with exact normals, a source at the north pole and a sink at the south pole (radii "
        "0.1), deviation from the meridians outside 0.3 rad of the poles, three samplings (seeds 20, 21, 22). At "
        "each sampling the test requires of the default wavefront (first-order fit, smoothed-distance order) a mean "
        "deviation of at most 4 degrees and a 99th percentile of at most 12 degrees, no fallback, and exactly the "
        "two poles as singularities, each of index +1; 10 Jacobi or Gauss-Seidel passes never raise the energy from "
        "one pass to the next, and 10 block Gauss-Seidel passes end below 10 Jacobi passes. With `-s` it prints the "
        "deviations of the other wavefront options (`Wavefront_order`, `Direction_estimator`): the paper's Eq. 2 "
        "(sum, then project) in the order of Eq. 1's distance, the transported average (smallest rotation between "
        "normals) in either order, and the first-order fit in Eq. 1's order.")
    doc.append(
        "The first-order fit evaluates a weighted linear fit of the directed neighbors' directions at the point, "
        "not their average at their centroid behind the front; it extrapolates only as far as the neighbors spread. "
        "The smoothed-distance order takes the front by a local linear fit of Eq. 1's distance, which keeps it close "
        "to a geodesic circle; shortest paths through random samples zigzag, and the paper's front is ragged. `dist` "
        "in the output stays exactly Eq. 1's: `\"field: wavefront dist is Dijkstra's, and constrained points never "
        "change\"` requires it equal, at every point, to `boost::dijkstra_shortest_paths` on the same graph, in "
        "either order. Relaxation changes little: the energy is nearly flat under a slow twist of the whole field.")
    doc.append(
        f"**The bunny.** `{TESTS} \"field: the bunny from a source on the head to a sink under the feet\" -s` and "
        "`examples/sources_and_sinks`: bunny00.off's vertices with estimated normals, a source on top of the head "
        "at (-0.33, 0.296, 0.13) and a sink under the front feet at (-0.26, -0.49, 0), radii 0.05. The test requires "
        "that every point gets a unit tangent direction with no fallback, and that the singularities' indices sum to "
        "2 after the wavefront and after 10 passes (Poincare-Hopf); `-s` prints the spurious singularities, those "
        "not within the discontinuities' radii plus h. They sit at the ears, a pair at each (a +1 at the tip, a "
        "saddle at its base), where both fronts meet. Harmonic guidance removes them (next section).")
    lines = results.bench("field")
    if not lines:
        doc.append("**Speed.** " + missing(BENCH + "field"))
    else:
        doc.append(f"**Speed.** `{BENCH}field`: uniform unit-sphere samples with exact normals, a source and a sink "
                   "at the poles; the bunny's vertices with estimated normals, source and sink as above.")
        rows = [[field_label(r), sig(r["mean_neighbors"]), secs(r["wavefront_seconds"]),
                 secs(r["relaxation_10_passes_seconds"]), secs(r["wavefront_plus_relaxation_seconds"]),
                 ratio(r["wavefront_plus_relaxation_over_knn"]),
                 f"{sig(r['wavefront_peak_rise_bytes_per_point'])} / {sig(r['relaxation_peak_rise_bytes_per_point'])} B/point"]
                for r in lines]
        doc.append(table(["input", "neighbors", "wavefront", "10 Jacobi passes", "wavefront + passes", "/ CGAL kNN",
                          "peak rise: wavefront / passes"], rows))
        doc.append("In the default (geodesic) order the arrival times are known before the front moves: the front "
                   "goes by levels of its order of conquest, each level's estimates in parallel (Eq. 1's order keeps "
                   "a heap, sequential). Dijkstra's distances run beside the edge weights; relaxation is parallel "
                   "and computes the energy from the same sums as the update.")


def guides_section(results, doc):
    doc.append("## Guides and symmetry")
    doc.append(
        f"`{TESTS} \"[guides]\" -s` (and `examples/sources_and_sinks`, `examples/line_and_cross_fields`); each "
        "case names the bound its test asserts:")
    doc.append(table(["case (test)", "the test requires"], [
        ["unit sphere, 20k samples, poles, radii 0.1, outside 0.3 rad of the poles (`\"guides: harmonic guidance on "
         "the unit sphere follows the meridians\"`): the potential's gradient",
         "mean at most 0.2 deg and 99th percentile at most 1 deg from the meridians"],
        ["same, then 10 guided passes (guide weight 1, the default)",
         "mean at most 1.5 deg, 99th percentile at most 5 deg; exactly two singularities, none spurious"],
        ["same: the potential against a + b log tan(theta/2)",
         "within 0.005 of the fit and of the continuous caps' potential, b within 1% of the continuous one's; no "
         "free value "
         "beyond the boundary's (the maximum principle); the direct solver, no component without a boundary"],
        ["bunny, source on the head, sink under the feet (`\"guides: the bunny with harmonic guidance has no "
         "singularity but the source and the sink\"`)",
         "the harmonic gradient and the guided field each have exactly two singularities, of index 1, none spurious "
         "(`-s` prints the paper's method's spurious count)"],
        ["hand (1,197 points), wrist to fingertip, the mesh's normals (`\"guides: the hand, from the wrist to a "
         "fingertip\"`)", "exactly two singularities, none spurious"],
        ["hand, estimated normals, normal agreement 60 deg (default)",
         "the sink is a singularity of index 1; any other singularity away from the discontinuities is seen by one "
         "ring only (not confirmed on a loop)"],
        ["hand, estimated normals, no normal agreement (180 deg)",
         "no singularity of index 1 at the sink: the field runs across the touching fingers and the sink's index is "
         "lost"],
        ["dead-end tube 40 radii long (`\"guides: harmonic guidance follows the gradient to the end of a dead end\"`)",
         "more than 5,500 points between z = 0.4 and 1.8, every one with a guide direction, none more than 10 deg "
         "from the analytic gradient; no spurious singularity; residual below 1e-20"],
        ["dead-end tube 60 radii long (`\"guides: the harmonic angle and the potential keep a dead end's orientation "
         "to its tip\"`)",
         "(u, theta) keeps its orientation at every one of more than 9,000 points between z = 0.4 and 2.6, where "
         "from the values rounded to doubles alone more than a quarter have a zero Jacobian"],
        ["harmonic angle on 20k sphere samples, against the analytic conjugate and the longitude (`\"guides: the "
         "harmonic angle ...\"`)", "mean at most 0.25 deg, worst at most (h / 0.3)^2 rad, beyond 0.3 of the centers"],
        ["sphere, N = 2 and N = 4 from a random direction, 50 passes (`\"guides: line and cross fields on the sphere "
         "have indices in 1/N summing to 2\"`)", "2N singularities, each of index 1/N; sum 2"],
        ["bunny line field (N = 2) on curvature, 20 passes, guide weight 0.1 / 1 / 10 (`\"guides: the guide weight "
         "is a dial between smoothness and the bunny's curvature lines\"`)",
         "the energy grows and the discrepancy from the guide falls with the weight"],
        ["cylinder radius 0.5, 8k samples (`\"guides: principal curvatures of a cylinder\"`)",
         "curvatures within 0.05 of (0, -2) and directions within 2 deg of the circles at the 99th percentile; "
         "confidence above 0.95 at the 1st percentile"],
    ]))
    doc.append(
        "On the hand a singularity with estimated normals, where one appears, lies where the scan is sparsest and "
        "the estimated normals are far off the mesh's. The bunny's curvature line field has many singularities: "
        "umbilics and noise in the curvature directions, many closer together than the detector resolves.")
    doc.append(
        "The dead-end tube is why the potential is refined in double-double arithmetic: far into a limb u varies "
        "below a double's resolution of its value, and solved in double alone the same tube has points far off the "
        "gradient and spurious singularities. Inside the discontinuities the potential continues as the logarithm "
        "of the distance to the center, with the flux through the rim, which is what a point source at the true "
        "center gives; a constant over the samples inside would move the effective center and turn the "
        "streamlines.")
    corpus_fields_guidance(results, doc)
    lines = results.bench("field")
    if not lines:
        doc.append("**Speed.** " + missing(BENCH + "field"))
    else:
        doc.append(f"**Speed.** `{BENCH}field`, inputs as above:")
        rows = [[field_label(r), sig(r["mean_neighbors"]), secs(r["harmonic_guidance_seconds"]),
                 f"{r['harmonic_solver']}" + (f", {count(r['harmonic_iterations'])} iterations"
                                              if r.get("harmonic_iterations") else ""),
                 per_point(r["harmonic_peak_rise_bytes_per_point"]), secs(r["principal_curvatures_seconds"])]
                for r in lines]
        doc.append(table(["input", "neighbors", "harmonic guidance", "its solver", "its peak rise",
                          "principal curvatures (40 nearest)"], rows))
        doc.append(
            "Up to 200,000 unknowns harmonic guidance solves by Eigen's sparse LDLT factorization (AMD ordering); "
            "above, by conjugate gradients preconditioned by smoothed-aggregation multigrid, whose iterations "
            "cover every solve (the first, the two that settle the flux inside the discs, and the double-double "
            "refinement, which stops once a correction turns no gradient by a microradian). The rest of its time "
            "is the umbrellas' Delaunay triangulations, built once for the weights and the gradient, and the "
            "gradient's fits.")


def clean_run(r):
    return r.get("spurious", 0) == 0 and r.get("mesh_spurious", 0) == 0


def corpus_fields_guidance(results, doc):
    runs = results.corpus_fields_runs()
    command = BENCH + "corpus_fields"
    if not runs:
        doc.append("**Limbed shapes.** " + missing(command))
        return
    shapes = []
    for r in runs:
        if r["shape"] not in shapes:
            shapes.append(r["shape"])
    placements = {}
    for r in runs:
        placements.setdefault(r["shape"], set()).add(r["placement"])
    drawn = max(len(p) for p in placements.values()) - 1
    kinds = [k for k in ("mesh", "estimated") if any(r["normals"] == k for r in runs)]
    per_kind = []
    for k in kinds:
        of_kind = [r for r in runs if r["normals"] == k]
        label = "the mesh's normals" if k == "mesh" else "estimated ones"
        per_kind.append(f"{count(sum(1 for r in of_kind if clean_run(r)))} of {count(len(of_kind))} runs with {label}")
    clean_shapes = [s for s in shapes if all(clean_run(r) for r in runs if r["shape"] == s)]
    text = (f"**Limbed shapes.** `{command}`: the {count(len(shapes))} closed genus-0 meshes of CGAL's demo data, for "
            f"the longest-axis placement and {count(drawn)} placements drawn at random, with "
            + " and with ".join("the mesh's normals" if k == "mesh" else "estimated normals" for k in kinds)
            + f" ({count(len(runs))} runs). No spurious singularity, by the library's finder and on the mesh's "
            "triangles: " + "; ".join(per_kind) + ". ")
    if clean_shapes:
        text += (f"{plural(len(clean_shapes), 'shape is', 'shapes are')} clean for every placement and both normals: "
                 + join_and(clean_shapes) + ". ")
    dirty = [s for s in shapes if s not in clean_shapes]
    if dirty:
        text += "The others: " + ", ".join(dirty) + "."
    doc.append(text)
    judged = [r for r in runs if "coordinate_triangles" in r]
    without_angle = [r for r in runs if "angle_error" in r]
    if judged:
        worst = {}
        for r in judged:
            share = (r["coordinate_flipped"] + r["coordinate_degenerate"]) / max(r["coordinate_triangles"], 1)
            worst[r["shape"]] = max(worst.get(r["shape"], 0), share)
        turned = sorted((s for s in worst if worst[s] > 0), key=lambda s: -worst[s])
        flat = [s for s in shapes if s in worst and worst[s] == 0]
        text = ("The coordinates (u, theta) turn mesh triangles over (or to zero area), away from the discs, on "
                f"{count(len(turned))} of the {count(len(worst))} shapes")
        if turned:
            text += ("; the largest share per shape: "
                     + ", ".join(f"{s} {percent(worst[s], 2)}" for s in turned[:10])
                     + (", ..." if len(turned) > 10 else ""))
        if flat:
            text += "; none on " + join_and(flat)
        text += "."
        if without_angle:
            text += f" {plural(len(without_angle), 'run has', 'runs have')} no angle (no part of the Laplacian joins the source to the sink)."
        doc.append(text)
    doc.append('Design notes: [design.md](design.md), "Harmonic guidance on shapes with limbs".')


def optimum_section(results, doc):
    doc.append("## Smoothest field and multiresolution relaxation")
    doc.append(f"`{TESTS} \"[optimum]\" -s`:")
    doc.append("\n".join([
        "- On a strip between two constrained line directions (`\"optimum: on a strip between two constrained line "
        "directions, the smoothest line fields are the analytic ones\"`) the exact line field must lie within 1 "
        "degree on average (5 at most) of the analytic one, its solve converge to a residual of at most 1e-6 over "
        "at least 2 levels, and the multigrid solve agree with Eigen's sparse LDLT of the whole system within 0.01 "
        "degrees. Multiresolution relaxation (block Gauss-Seidel passes, 3 levels) must end within 1.5 degrees on "
        "average (4 at most) of the smoothest unit line field, whose angle grows linearly along the strip, and below "
        "the exact field's energy.",
        "- On 100k sphere samples with a source and a sink (`\"optimum: on the sphere the exact field is close to the "
        "meridian field, and multiresolution relaxation reaches it\"`) the exact field must have only the two poles "
        "as singularities and lie less than 2 degrees from the meridians on average (10 at most); the paper's "
        "wavefront with 10 passes and multiresolution relaxation must each come within 1% of its energy and above "
        "the lower bound, and the 5-pass setting within 1% of it too, closer with block Gauss-Seidel passes than "
        "with Jacobi passes (`-s` prints both ratios); 10 passes without the levels leave more than half of the "
        "points undirected.",
        "- The same fields at 1 and 2 threads; the guide as a soft term; without any constraint the exact field is "
        "the least eigenvector (its bound is the least eigenvalue of a dense solve; index sum 2 on the sphere); "
        "every method and symmetry writes unit tangent directions.",
    ]))
    scaling = scaling_lines(results)
    iterations = [(scaling_name(r), r.get("exact_iterations")) for r in scaling if r.get("exact_iterations")]
    if iterations:
        doc.append(
            "The conjugate gradients with the multigrid V-cycle take "
            + join_and([f"{count(n)} iterations on {name}" for name, n in iterations])
            + f" (`{BENCH}scaling`, inputs under \"Scaling and memory\"). A block Gauss-Seidel pass runs in place "
            "within blocks of 4,096 consecutive vertices of the spatial order, Jacobi between blocks, at little more "
            "cost than a Jacobi pass; 10 such passes end below 10 Jacobi passes (`\"field: on the unit sphere the "
            "wavefront follows the meridians\"` requires it).")
    if not scaling:
        doc.append(missing(BENCH + "scaling --table build/bench/scaling.tsv", "Energies over the exact optimum"))
        return
    doc.append(f"Energies over the exact optimum, `{BENCH}scaling` (inputs under \"Scaling and memory\"):")
    rows = []
    for key, label in (("relaxation", "the paper's: wavefront + 10 Jacobi passes"),
                       ("multiresolution", "multiresolution, 10 passes per level (the default)"),
                       ("multiresolution_5", "multiresolution, 5 passes per level")):
        rows.append([label] + [ratio(r.get(f"{key}_over_optimum"), 4) for r in scaling])
    doc.append(table(["pipeline"] + [scaling_name(r) for r in scaling], rows))
    below = [(scaling_name(r), min(r.get(f"{k}_over_optimum", 2) for k in ("relaxation", "multiresolution",
                                                                           "multiresolution_5")))
             for r in scaling]
    below = [(n, v) for n, v in below if v < 0.995]
    text = "The exact field normalizes the quadratic minimizer, so a unit field can end below its energy"
    if below:
        text += " (" + ", ".join(f"{ratio(v, 4)} on {n}" for n, v in below) + ")"
    text += "."
    high = [(scaling_name(r), r["relaxation_over_optimum"]) for r in scaling
            if (r.get("relaxation_over_optimum") or 0) > 1.05]
    if high:
        text += (" Where the paper's pipeline ends far above the optimum ("
                 + ", ".join(f"{n}: {ratio(v, 4)}" for n, v in high)
                 + "), it keeps the wavefront's extra vortices, which local passes do not remove.")
    text += " The multiresolution hierarchy's coarsest level holds at most 10,000 points."
    doc.append(text)


def polar_input(r):
    """The input of a line of benchmark/polar: the bunny, or the sphere with its size."""
    return "bunny" if r["input"] == "bunny" else "sphere " + points_name(r["points"])


def surface_section(results, doc):
    doc.append("## Projection, streamlines, polar coordinates, iso-contours")
    doc.append(f"`{TESTS} \"[surface]\" -s`, on the unit sphere (20k samples) unless stated:")
    polar_lines = results.bench("polar")
    reuse = {r["input"]: r for r in polar_lines if r["method"] == "reuse streamlines"}
    traced_note = ""
    sphere_reuse = [r for k, r in reuse.items() if k.startswith("sphere")]
    if sphere_reuse:
        traced_note = (" In this run (`" + BENCH + "polar`) reusing streamlines traces "
                       + ", ".join(f"{count(r['traced_points'])} of the {points_name(r['points'])} sphere's points"
                                   for r in sorted(sphere_reuse, key=lambda r: r["points"]))
                       + (f" and {count(reuse['bunny']['traced_points'])} of the bunny's {count(reuse['bunny']['points'])}"
                          if "bunny" in reuse else "") + ".")
    bunny_note = ""
    if "bunny" in reuse:
        bunny_note = (f" ({count(reuse['bunny']['without_sink'])} of the bunny's points in `{BENCH}polar`, "
                      f"{count(reuse['bunny']['without_source'])} without a source)")
    doc.append("\n".join([
        "- **Projection** (`\"surface: MLS and jet projection onto the unit sphere\"`). 2,000 queries up to 0.05 off "
        "the sphere: `MLS_projection` and `Jet_projection` must project every one, their feet within 1e-3 of radius "
        "1 and their normals within 1 degree of the radial direction; `-s` prints the measured maxima. Far from "
        "every sample there is no surface.",
        "- **Streamlines** (`\"surface: RK4's error falls faster than Euler's as the step halves\"`). On the exact "
        "sphere along a circle of latitude, halving the step from 0.04 to 0.02 to 0.01 must divide Euler's drift "
        "by 2 within 10% and RK4's by more than 8, RK4's staying below a hundredth of Euler's; with the field "
        "sampled from the 20k samples, Euler's drift at 0.01 must be below a third of its drift at 0.04 and RK4's "
        "below Euler's. Streamlines of the harmonically guided field from colatitude 0.6 at 12 longitudes, both "
        "ways (`\"surface: streamlines of the harmonic field follow the meridians into the sink\"`), must end in "
        "the right discontinuity, within h/4 of their meridian's plane, their length within h/4 + 0.01 of the "
        "geodesic distance to the cap.",
        "- **Traced polar coordinates** (`polar_parameterization`, `\"surface: polar coordinates on the sphere are "
        "colatitude and longitude\"`, tagged `[slow]`): source at the north pole (reference +x), sink at the south "
        "pole, harmonic guidance with guide weight 1, Euler with e = h/4, outside 0.3 rad of the poles. The test "
        "requires a mean relative error of r of at most 0.5% and a mean error of theta of at most 1.5 degrees, "
        "every point answered; reusing streamlines (the default) must match tracing every point within 0.1 degrees "
        "of theta error and 0.05% of r error, change theta by at most 0.5 degrees and r by at most 0.1% on average, "
        "and trace fewer than a quarter of the points. `-s` prints the errors of both and of the paper's field.",
        "",
        "  Reusing streamlines gives every point that lies close to a traced streamline (closer than tan(0.1 "
        "degree) times the distance to the nearer center) that streamline's values." + traced_note + " On a plane "
        "with a source r must be off by at most 0.5% on average (`\"surface: on a plane around a source, r is the "
        "distance to the center\"`). On the bunny, streamlines that run into the holes of the scan under the body, "
        "where no sample lies within h, stop there (\"left the surface\") and reach no sink" + bunny_note + ".",
        "- **Harmonic polar coordinates** (`harmonic_polar`, `dirfield polar`'s default with one source and one "
        "sink; `\"cli: field with a symmetry and a guide\"`): on 4,000 random unit-sphere samples theta must lie "
        "within 1.5 degrees of the longitude, t within 0.02 of the area's share and the directions within 5 degrees "
        "everywhere beyond the discs.",
        "- **Iso-contours** (`\"surface: iso-contours around the north pole are circles of latitude, written as "
        "OBJ\"`). Around the north pole, 24 angles and 5 distances: every contour must be closed, of 24 points, "
        "each within 0.01 of its circle of latitude.",
    ]))
    commands = {r["command"]: r for r in results.bench("commands")}
    scaling = [r for r in scaling_lines(results) if r.get("polar_seconds") is not None]
    text = "Speed. "
    if "polar" in commands:
        c = commands["polar"]
        text += (f"`{BENCH}commands`: the whole `dirfield polar` on the bunny (reading the file, estimating normals, "
                 f"harmonic coordinates, writing the PLY), median of 3, {secs(c['seconds'])}. ")
    else:
        text += missing(BENCH + "commands", "The whole `dirfield polar`") + " "
    if scaling:
        text += (f"Traced polar coordinates (reusing streamlines, Euler, e = h/4), `{BENCH}scaling`: "
                 + ", ".join(f"{secs(r['polar_seconds'])} on {points_name(r['points'])} sphere points" for r in scaling)
                 + ".")
    else:
        text += missing(BENCH + "scaling --table build/bench/scaling.tsv", "Traced polar coordinates at growing sizes")
    doc.append(text)
    if not polar_lines:
        doc.append(missing(BENCH + "polar"))
    else:
        doc.append(f"`{BENCH}polar`: both tracing methods; the field is harmonic guidance and 10 guided passes.")
        rows = [[polar_input(r), r["method"],
                 count(r["points"]), secs(r["field_seconds"]), secs(r["polar_seconds"]),
                 sig(r["polar_microseconds_per_point"]) + " us", ratio(r["polar_over_field"]),
                 count(r["traced_points"]), count(r["without_source"]), count(r["without_sink"])]
                for r in polar_lines]
        doc.append(table(["input", "method", "points", "field", "polar coordinates", "per point", "polar / field",
                          "traced", "without a source", "without a sink"], rows))
    harmonic = results.bench("polar_harmonic")
    if not harmonic:
        doc.append(missing(BENCH + "polar", "Harmonic polar coordinates"))
    else:
        doc.append(f"`{BENCH}polar`, harmonic polar coordinates (`harmonic_polar_field`, what `dirfield polar` computes "
                   "with one source and one sink: the potential, its gradient as the field, the angle and t), from the "
                   "graph, against CGAL's plain kNN query over the same points (k = 16, one thread) in the same run:")
        rows = [[polar_input(r), count(r["points"]),
                 secs(r["seconds"]), secs(r["knn_unit_seconds"]), ratio(r["knn_units"]),
                 per_point(r["peak_rise_bytes_per_point"]),
                 "sparse Cholesky" if r["direct"] else "multigrid conjugate gradients"] for r in harmonic]
        doc.append(table(["input", "points", "harmonic polar coordinates", "kNN unit", "/ kNN", "peak rise", "solver"],
                         rows))


def map_section(results, doc):
    doc.append("## Maps between surfaces")
    maps = results.bench("map")
    fan = next((r for r in maps if r.get("from") == "bunny00.off" and r.get("to") == "sphere_20k_normal.xyz"), None)
    back = next((r for r in maps if r.get("from") == "unit sphere samples"), None)
    harmonic = next((r for r in maps if r.get("method") == "harmonic"), None)
    doc.append(
        f"**Streamline fans** (`Surface_map.h`). `{TESTS} \"[map]\" -s` and `{BENCH}map`; `examples/bunny_to_sphere` "
        "makes the same map. The sphere scan is `sphere_20k_normal.xyz`, jet-smoothed, with estimated normals.")
    rows = [
        ["bunny00.off (estimated normals; source on the head, sink under the body) onto the sphere scan (poles) "
         "(`\"map: the Stanford bunny onto the unit sphere\"`)",
         "test: at most 0.1% of the triangles flipped, none outside the discs; images' area / 4 pi within 1% signed "
         "and 2% unsigned; 99.9% of the round trips bunny -> sphere -> bunny within 1% of the diagonal"],
    ]
    if fan:
        rows.append(["the same map in `benchmark/map`",
                     f"{count(fan['unmapped'])} of {count(fan['points'])} unmapped; {count(fan['flipped_triangles'])} "
                     f"triangles flipped; area / 4 pi: signed {ratio(fan['signed_area'], 4)}, unsigned "
                     f"{ratio(fan['unsigned_area'], 4)}"])
    rows += [
        ["two sources (head, back), two sinks (under the body, front feet), alike on the sphere",
         "test: 2 saddles on each surface, every point mapped (`-s` prints the flipped triangles and areas)"],
        ["unit sphere (20k) onto the sphere of radius 2 (30k), poles (`\"map: the unit sphere onto the sphere of "
         "radius 2, with one and with two sources and sinks\"`, `[slow]`)",
         "test: every point mapped; images off 2p by less than 0.2% of the radius on average, 0.5% at the 99th "
         "percentile, 1% at most; round trips within 1% of the diagonal at the 99.9th percentile"],
        ["same, two sources and two sinks", "test: as above, and the two saddles the map finds within 0.02 of the poles"],
        ["same, one pair, the exact meridian field at the samples", "test: every image within 1% of the radius of 2p"],
    ]
    if fan:
        rows.append(["mapping time, bunny onto the sphere scan (median of 3)",
                     f"{secs(fan['map_seconds'])}, {sig(fan['microseconds_per_point'])} us per point; making the "
                     f"surfaces ready: {secs(fan['prepare_bunny_seconds'])} for the bunny, "
                     f"{secs(fan['prepare_sphere_seconds'])} for the sphere (fields and fans of "
                     f"{count(fan['fan_streamlines'])} streamlines in all)"])
    if back:
        rows.append([f"mapping time, {points_name(back['points'])} unit-sphere samples onto the bunny",
                     f"{secs(back['map_seconds'])}, {sig(back['microseconds_per_point'])} us per point, "
                     f"{per_point(back['peak_rise_bytes_per_point'])} peak rise; {count(back['unmapped'])} unmapped"])
    doc.append(table(["case", "result"], rows))
    if not maps:
        doc.append(missing(BENCH + "map", "Mapping times"))
    doc.append(
        "What limits the sphere-to-sphere map is the fields, not the map: with the exact field sampled at the "
        "points the test's bound is met everywhere. The two samplings' potentials label the same circle of "
        "latitude a little differently, since the conductance near a small source depends on the few samples "
        "around it. The angle coordinate is read where a streamline crosses the circle of three source radii (at "
        "least the radius plus 2 h), where the field is closer to the longitude than at the rim. The progress along "
        "a streamline is the harmonic potential relabeled by the area below its levels; with the paper's t (the "
        "fraction of the streamline's length) as progress, triangles of the bunny flip, since streamlines into the "
        "ears are much longer than their neighbors. With two pairs the map matches the saddles and maps a disc of "
        "the sampler's radius around each like a discontinuity's inside, where the rim's image winds once around "
        "the other saddle.")
    doc.append(
        f"**Harmonic map** (`harmonic_map.h`, one source and one sink). `{TESTS} \"map: the harmonic map takes the "
        "bunny onto spheres and placements its fan map folded on\"`: the bunny onto a sphere of radius 3 with 25,000 "
        "random samples, also with the source on an ear's tip, and onto a sphere of radius 0.5 with 100,000 samples. "
        "The test requires no point unmapped, at most 0.1% of the triangles flipped and none outside the discs, "
        "coverage within 1% (signed) and 2% (unsigned), 99.9% of the round trips within 1% of the diagonal: the "
        "criteria below.")
    if harmonic:
        doc.append(
            f"`{BENCH}map`, the bunny onto the radius-3 sphere of 25,000 samples: {count(harmonic['unmapped'])} "
            f"unmapped, {count(harmonic['flipped_triangles'])} triangles flipped "
            f"({count(harmonic['flipped_outside_discs'])} outside the discs), area / 4 pi signed "
            f"{ratio(harmonic['signed_area'], 4)}, unsigned {ratio(harmonic['unsigned_area'], 4)}.")
    corpus_fields_maps(results, doc)
    corpus_fields_roughness(results, doc)
    commands = {r["command"]: r for r in results.bench("commands")}
    text = "Speed. "
    if "map" in commands:
        c = commands["map"]
        text += (f"`{BENCH}commands`: the whole `dirfield map` of the bunny onto the radius-3 sphere of 25,000 "
                 f"samples, reading the files and estimating the bunny's normals, median of 3, {secs(c['seconds'])}. ")
    else:
        text += missing(BENCH + "commands", "The whole `dirfield map`") + " "
    if harmonic:
        text += (f"`{BENCH}map` times its parts in process: the bunny's chart {secs(harmonic['bunny_chart_seconds'])}, "
                 f"the sphere's {secs(harmonic['sphere_chart_seconds'])}, the map {secs(harmonic['map_seconds'])}; "
                 f"{secs(harmonic['whole_seconds'])} in all.")
    else:
        text += missing(BENCH + "map", "Its parts in process")
    doc.append(text)


def map_meets_criteria(m, triangles):
    return (m["flipped"] <= 0.001 * triangles and m["flipped_outside"] == 0 and m["unmapped"] == 0
            and abs(m["signed_area"] - 1) <= 0.01 and abs(m["unsigned_area"] - 1) <= 0.02 and m["round_trip"] >= 0.999)


def corpus_fields_maps(results, doc):
    runs = [r for r in results.corpus_fields_runs() if r.get("maps")]
    summary = results.corpus_fields_summary()
    command = BENCH + "corpus_fields"
    if not runs:
        doc.append(missing(command, "The maps of every closed genus-0 shape"))
        return
    spheres = []
    for m in runs[0]["maps"]:
        spheres.append(f"radius {num(m['sphere_radius'])} with {count(m['sphere_samples'])} random samples")
    shapes = []
    for r in runs:
        if r["shape"] not in shapes:
            shapes.append(r["shape"])
    # The maps' lines give no triangle count: the benchmark's meshes are closed, connected, genus 0 and
    # triangulated, so F = 2 V - 4 (Euler).
    good = {s: True for s in shapes}
    total_maps = total_triangles = 0
    for r in runs:
        triangles = 2 * r["points"] - 4
        for m in r["maps"]:
            total_maps += 1
            total_triangles += triangles
            good[r["shape"]] = good[r["shape"]] and map_meets_criteria(m, triangles)
    failing = sum(1 for r in runs for m in r["maps"] if not map_meets_criteria(m, 2 * r["points"] - 4))
    flipped = sum(m["flipped"] for r in runs for m in r["maps"])
    flipped_outside = sum(m["flipped_outside"] for r in runs for m in r["maps"])
    unmapped = sum(m["unmapped"] for r in runs for m in r["maps"])
    worst_trip = min(m["round_trip"] for r in runs for m in r["maps"])
    seconds = sum(r.get("seconds", 0) + r.get("angle_seconds", 0) + sum(m["seconds"] for m in r.get("maps", []))
                  for r in results.corpus_fields_runs())
    all_good = [s for s in shapes if good[s]]
    text = (f"`{command}`: {count(total_maps)} maps ({count(len(shapes))} shapes, each placement, "
            f"{' and '.join(sorted({r['normals'] for r in runs}, reverse=True))} normals, onto "
            f"{count(len(spheres))} spheres: " + "; ".join(spheres) + ") and back. ")
    text += ("No point is left unmapped. " if unmapped == 0 else f"{count(unmapped)} points are left unmapped. ")
    if all_good:
        text += "Every map of " + join_and(all_good) + " meets the criteria above"
    else:
        text += "No shape has every map within the criteria above"
    text += (f"; on shapes with limbs and touching sheets the coordinates turn over and the map folds there: "
             f"{count(failing)} of the {count(total_maps)} maps miss a criterion, {count(flipped)} of "
             f"{sig(total_triangles)} carried triangles are flipped ({count(flipped_outside)} away from the discs), "
             f"the worst round trip brings {percent(worst_trip)} of the points back within 1%. The timed parts of "
             f"the run (fields, angles, maps) take {sig(seconds / 60)} minutes.")
    doc.append(text)
    if summary:
        differ = []
        for key, value in (("maps", total_maps), ("map_triangles", total_triangles), ("map_flipped", flipped),
                           ("maps_failing", failing)):
            # (the summary's numbers are printed to 6 significant digits)
            if key in summary and abs(summary[key] - value) > 5e-6 * max(abs(value), 1):
                differ.append(f"{key} {count(summary[key])} against {count(value)}")
        if differ:
            doc.append("The benchmark's summary line differs from the sum of its run lines ("
                       + "; ".join(differ) + "): the results file holds lines of more than one run.")



def corpus_fields_roughness(results, doc):
    runs = [r for r in results.corpus_fields_runs() if "roughness_t" in r]
    if not runs:
        return
    infinite = float("inf")
    for r in runs:  # null: not finite (t or theta constant along most edges, a zero median)
        for key in ("roughness_t", "roughness_theta", "roughness_coordinates", "roughness_mesh_potential"):
            if r[key] is None:
                r[key] = infinite
    def ratios(key, reference):
        return sorted(r[key] / reference(r) for r in runs)
    coordinates = lambda r: r["roughness_coordinates"]
    smooth = lambda r: max(r["roughness_coordinates"], r["roughness_mesh_potential"])
    def above(reference):
        return sum(1 for r in runs if max(r["roughness_t"], r["roughness_theta"]) > 1.2 * reference(r))
    shapes = []
    for r in runs:
        if r["shape"] not in shapes:
            shapes.append(r["shape"])
    within_smooth = [name for name in shapes
                     if all(max(r["roughness_t"], r["roughness_theta"]) <= 1.2 * smooth(r) for r in runs if r["shape"] == name)]
    def worst_and_median(values):
        finite = [v for v in values if v != infinite]
        return f"{sig(finite[-1])} (median {sig(values[len(values) // 2])})"
    doc.append(
        f"**Roughness of the chart.** The same runs ({count(len(runs))}), on each mesh away from the discs: the 99th "
        "percentile over the vertices of |the umbrella Laplacian of f| over the median |f_i - f_j| along the edges "
        "(`roughness`, examples/common/map_quality.h), for the chart's t and theta. Against the coordinate functions "
        f"(the largest of x, y and z): t at most {worst_and_median(ratios('roughness_t', coordinates))} times theirs, "
        f"theta at most {worst_and_median(ratios('roughness_theta', coordinates))}; {count(above(coordinates))} runs "
        f"above 1.2 times (of them {count(sum(1 for r in runs if r['roughness_t'] == infinite))} with t constant "
        "along most edges, where the measure has no scale and the worst figures leave them out). The measure's scale is one median over the whole mesh, so a smooth function whose gradient "
        "is large in places (near a disc, across a neck) reads as rough there: the mesh's own harmonic potential "
        "between the same discs (its cotangent Laplacian, no point cloud) is the smooth reference with that "
        "gradient. Against the larger of the two references: t at most "
        f"{worst_and_median(ratios('roughness_t', smooth))}, theta at most "
        f"{worst_and_median(ratios('roughness_theta', smooth))}; {count(above(smooth))} runs above 1.2 times; every run "
        f"within it on {join_and(within_smooth) if within_smooth else 'no shape'}. "
        f"`{TESTS} \"map: the harmonic map takes the bunny onto spheres and placements its fan map folded on\"` "
        "requires t and theta on the bunny at most 1.2 times the larger reference, for the test's placement and "
        "with the source on an ear's tip.")

def texture_blocks(results):
    """The texture lines in blocks, one per exemplar and mode: accelerated, one pass, exhaustive."""
    blocks = []
    for r in results.bench("texture"):
        if r["search"] == "accelerated" or not blocks:
            blocks.append({})
        blocks[-1][r["search"]] = r
    for b in blocks:
        first = next(iter(b.values()))
        b["_exemplar"] = first["exemplar"]
        b["_runs"] = b.get("accelerated", first)["runs"]
    # `texture` (accelerated 7 runs, exhaustive 3) and `texture --patterns` (3 and 1) print the same lines:
    # told apart by their runs.
    runs = sorted({b["_runs"] for b in blocks})
    if len(runs) > 1:
        return [b for b in blocks if b["_runs"] == runs[-1]][:1], [b for b in blocks if b["_runs"] != runs[-1]]
    if len(blocks) == 1:
        return blocks, []
    return [], blocks


def texture_section(results, doc):
    doc.append("## Texture synthesis")
    doc.append(
        f"**Quality.** `{TESTS} \"[texture]\" -s`. The stripe measure: the Pearson correlation of luminance between "
        "samples a given offset apart, for an exemplar of horizontal stripes 8 texels in period (4 dark rows, 4 "
        "light). Perfect stripes along the field give +1 along it at any distance and -1 across it at half a "
        "period. The mean matching error is each point's whole grid against its best exemplar window "
        "(`texture_matching_error`). Each case's test requires:")
    doc.append(table(["case (test)", "the test requires"], [
        ["plane, 20k samples, constant field at 0.5 rad (`\"texture: on a plane, stripes follow a constant field\"`)",
         "at least 0.7 along the field at one period, both searches; at most -0.5 across at half a period, the "
         "accelerated search (the exhaustive one's stripes vary in width)"],
        ["sphere, 40k samples, meridian field, within 20 degrees of the equator, seed 0 (`\"texture: on the sphere, "
         "stripes follow the meridians\"`)", "at least 0.5 along the meridians at one period, at most -0.5 along the "
         "parallels at half a period"],
        ["same, seeds 0 to 5, the share of the color gradient's energy east-west within 70 degrees of the equator "
         "(`\"texture: on the sphere, stripes follow the meridians from any start\"`, `[slow]`)",
         "at least 0.85 at every seed; at most 0.15 with the parallel field (the control)"],
        ["colors, threads (`\"texture: colors come from the exemplar, and a seed gives the same texture at 1 and 2 "
         "threads\"`)", "every color from the exemplar; the same texture at 1 and 2 threads; another seed, another "
         "texture"],
        ["the first pass's levels, plane, 20k samples (`\"texture: the first pass's levels put every vertex after "
         "what it sees\"`)", "every vertex in a later level than every vertex it sees; more than 10 seen cells "
         "per vertex; fewer than a tenth as many levels as vertices"],
        ["the candidates' window error (8-bit, exact) against the exhaustive sweep's (float), a random 37 x 23 "
         "exemplar, grids 3 x 3 to 31 x 31 with 10 to 100% of their cells (`\"texture: the packed window error "
         "equals the exhaustive sweep's\"`)", "a difference below 1e-6 at every window"],
        ["bunny, harmonic field head to feet, 7 x 7, wood1.pat cut to 64 x 64 and pine.pat (64 x 56) (`\"texture: on "
         "the bunny the accelerated search matches within 15% of the exhaustive one\"`)",
         "the mean matching error of the accelerated search, by default and in one pass, within 15% of the "
         "exhaustive search's"],
        ["grids cut from a 40 x 36 exemplar, 7 x 7, every 7th pixel (`\"texture: a grid cut from the exemplar finds "
         "its window in PCA coordinates\"`)", "95% find their window within a pixel in PCA coordinates; 80% with the "
         "rows past the center's empty"],
        ["similarity sets (4 per pixel) of wood1.pat cut to 48 x 48 (`\"texture: similarity sets hold windows nearly "
         "as close as the nearest\"`)", "a mean distance in PCA coordinates within 5% of the true 4 nearest's; none "
         "within a pixel of its own, none twice"],
        ["256 x 256 stripes of 8 rows, 8 distinct windows (`\"texture: windows that repeat exactly keep the kd-tree "
         "small and the similarity sets exact\"`)", "the kd-tree holds 128 pixels of each window; every similarity "
         "set holds 4 distinct pixels with its own window, none within a pixel"],
    ]))
    doc.append(
        "On the sphere, where the synthesis starts decides the stripes' width: grown outward along the diverging "
        "meridians, stripes from a start near a pole reach the equator too wide, so the first sphere test checks "
        "seed 0, which starts near the equator. The stripes follow the meridians from every start (the second "
        "sphere test).")
    seeds = results.bench("texture seeds")
    if not seeds:
        doc.append(missing(BENCH + "texture --seeds", "Matching error over random seeds"))
    else:
        n = count(seeds[0]["seeds"])
        doc.append(f"`{BENCH}texture --seeds` (random seeds 0 to {count(seeds[0]['seeds'] - 1)}, which set where the "
                   "synthesis starts and its draws), mean matching error on the bunny:")
        rows = []
        for r in seeds:
            def error(key):
                return f"{sig(r[key + '_least'])} to {sig(r[key + '_largest'])} (mean {sig(r[key + '_mean'])})"
            rows.append([r["exemplar"], error("accelerated"), error("one_pass"), error("exhaustive"),
                         f"default {count(r['accelerated_seeds_within_15_percent'])} of {n}; one pass "
                         f"{count(r['one_pass_seeds_within_15_percent'])} of {n}"])
        doc.append(table(["exemplar", "accelerated, default", "accelerated, one pass", "exhaustive",
                          "within 15% of the exhaustive search at the same seed"], rows))
    speed, patterns = texture_blocks(results)
    if not speed:
        doc.append("**Speed.** " + missing(BENCH + "texture"))
    else:
        b = speed[0]
        exhaustive = b.get("exhaustive")
        runs = f"medians of {count(b['_runs'])} accelerated" + (
            f" and {count(exhaustive['runs'])} exhaustive runs" if exhaustive else " runs")
        doc.append(
            f"**Speed.** `{BENCH}texture`: the bunny, {b['_exemplar']}, {count(b['accelerated']['neighborhood'])} x "
            f"{count(b['accelerated']['neighborhood'])}; {runs}. \"Setup\": the visiting order, the axes and the "
            "grids, which both searches share. \"Exemplar analysis\": the accelerated search's PCA, kd-tree and "
            "similarity sets. \"Searches\": the accelerated search's analysis and passes against the exhaustive pass.")
        rows = []
        refinements = b["accelerated"]["passes"] - 1 if "accelerated" in b else None
        labels = {"accelerated": f"accelerated, default (1 + {count(refinements)} refinement passes)",
                  "accelerated, one pass": "accelerated, one pass (`refinement_passes(0)`, as the paper's)",
                  "exhaustive": "exhaustive (the paper's, one pass)"}
        keys = {"accelerated": "accelerated", "accelerated, one pass": "one_pass"}
        for search in ("accelerated", "accelerated, one pass", "exhaustive"):
            r = b.get(search)
            if not r:
                continue
            versus = ""
            if exhaustive and search in keys:
                k = keys[search]
                versus = (f"{times(exhaustive[k + '_speedup'])} / {times(exhaustive[k + '_search_speedup'])} / "
                          f"{ratio(exhaustive[k + '_error_ratio'])}")
            rows.append([labels[search], secs(r["seconds"]), secs(r["setup_seconds"]),
                         secs(r["analysis_seconds"]) if search != "exhaustive" else "",
                         secs(r["search_seconds"]), sig(r["mean_matching_error"]),
                         sig(r["windows_compared"] / r["points"]), versus])
        doc.append(table(["search", "time", "setup", "exemplar analysis", "passes", "mean matching error",
                          "windows compared per vertex",
                          "against the exhaustive search: whole call / searches / error"], rows))
        if not exhaustive:
            doc.append("The exhaustive search is not timed in this run (`texture --quick`).")
        acc, one = b.get("accelerated"), b.get("accelerated, one pass")
        parts = []
        if one:
            parts.append(f"the first pass {secs(one['search_seconds'])} "
                         f"({sig(one['windows_compared'] / one['points'])} windows a vertex)")
        if acc and one and acc["passes"] > one["passes"]:
            refinements = acc["passes"] - one["passes"]
            parts.append(f"each refinement pass about {secs((acc['search_seconds'] - one['search_seconds']) / refinements)} "
                         f"({sig((acc['windows_compared'] - one['windows_compared']) / one['points'] / refinements)} "
                         "windows a vertex)")
        if acc:
            parts.append(f"the analysis {secs(acc['analysis_seconds'])}")
        text = ("Where the time goes (" + b["_exemplar"] + "): the setup's grids (each point flattens the points within "
                "reach of its grid, found in cubes of that reach, and gives each cell the closest), visiting order and "
                "axes; " + ", ".join(parts) + ". The first pass runs by levels, the small ones on the calling thread. "
                "The exhaustive pass is vectorized (cell by cell over whole rows of the exemplar")
        if exhaustive:
            text += f", {sig(1e9 * exhaustive['search_seconds'] / exhaustive['windows_compared'])} ns a window in wall time"
        text += "), and the candidates' errors are exact 8-bit sums in SSE2 registers."
        if exhaustive:
            text += (f" The shared setup is {percent(exhaustive['setup_seconds'] / exhaustive['seconds'], 2)} of the "
                     "exhaustive call, which bounds the whole call's speed-up.")
        doc.append(text)
    if not patterns:
        doc.append(missing(BENCH + "texture --patterns", "Other exemplars"))
    else:
        doc.append(
            f"`{BENCH}texture --patterns` (medians of {count(patterns[0]['_runs'])} accelerated runs, "
            f"{count(patterns[0].get('exhaustive', {}).get('runs', 0))} exhaustive; GIMP patterns cut to at most 64 x "
            f"64, and {count(sum(1 for b in patterns if 'uncut' in b['_exemplar']))} uncut). \"Searched\": the vertices whose k-coherence candidates all misfit in the first "
            "pass, which then search the kd-tree too.")
        rows = []
        for b in patterns:
            acc, one, ex = b.get("accelerated"), b.get("accelerated, one pass"), b.get("exhaustive")
            errors = " / ".join(sig(x["mean_matching_error"]) if x else "n/a" for x in (acc, one, ex))
            whole = searches = ""
            if ex:
                whole = f"{times(ex.get('accelerated_speedup'))} / {times(ex.get('one_pass_speedup'))}"
                searches = f"{times(ex.get('accelerated_search_speedup'))} / {times(ex.get('one_pass_search_speedup'))}"
            rows.append([b["_exemplar"], errors, count(acc["searched"]) if acc else "n/a",
                         secs(acc["analysis_seconds"]) if acc else "n/a", whole, searches])
        doc.append(table(["exemplar", "error: default / one pass / exhaustive", "searched", "exemplar analysis",
                          "whole call: default / one pass", "searches: default / one pass"], rows))
        doc.append(
            "Where many vertices search the kd-tree (the \"searched\" column), the accelerated search gains less. "
            "The larger the exemplar, the more the exhaustive search costs (it visits every window) and the more "
            "the analysis does.")
    repeats = results.bench("texture repeats")
    if not repeats:
        doc.append(missing(BENCH + "texture --repeats", "Exemplars whose windows repeat"))
    else:
        doc.append(f"`{BENCH}texture --repeats` (2-pixel stripes, whose windows repeat exactly; the whole "
                   "accelerated call on the bunny):")
        doc.append(table(["exemplar", "exemplar analysis", "whole call", "peak rise"],
                         [[r["exemplar"], secs(r["analysis_seconds"]), secs(r["seconds"]),
                           size(r["peak_rise_bytes"])] for r in repeats]))


def scaling_lines(results):
    lines = results.bench("scaling")
    return sorted(lines, key=lambda r: (r["input"] != "sphere", r["points"]))


def scaling_name(r):
    return f"{r['input']} {points_name(r['points'])}"


def scaling_section(results, doc, scaling_tsv):
    doc.append("## Scaling and memory")
    lines = scaling_lines(results)
    command = BENCH + "scaling --table build/bench/scaling.tsv"
    if not lines:
        doc.append(missing(command))
        return
    spheres = [r for r in lines if r["input"] == "sphere"]
    by_points = {r["points"]: r for r in spheres}
    factor = num(lines[0].get("spacing_factor"))
    doc.append(
        f"`{command}` (one run; `scripts/bench.sh` runs it and draws the plot). Uniform unit-sphere samples with "
        "exact normals and a source and a sink at the poles (radius 0.1); random points on the bunny's triangles "
        "(CGAL's `Random_points_in_triangle_mesh_3`, seed 1, CGAL's default random seeded too, so two processes give "
        "bit-identical inputs and fields) with estimated normals, a source on the head and a sink under the feet. "
        f"Radius {factor} average spacings (" + ", ".join(f"{sig(r['mean_neighbors'])} neighbors on {scaling_name(r)}"
                                                           for r in ([lines[0], lines[-1]] if len(lines) > 1 else lines)) + "). Each stage "
        "timed alone. The kNN cost unit here: CGAL's plain k-nearest query for every point, one thread, k the "
        "graph's mean degree.")
    ten_fold = 100000 in by_points and 1000000 in by_points
    header = ["stage"] + [scaling_name(r) for r in lines]
    if ten_fold:
        header.insert(1 + len(spheres), "sphere 1M / 100k")

    def row(label, value):
        cells = [value(r) for r in lines]
        if ten_fold:
            a, b = value(by_points[1000000], raw=True), value(by_points[100000], raw=True)
            cells.insert(len(spheres), ratio(a / b, 1) if a and b else "")
        return [label] + cells

    def stage(key):
        def value(r, raw=False):
            x = r.get(f"{key}_seconds")
            return x if raw else ("" if x is None else secs(x))
        return value

    def pipeline(key):
        def value(r, raw=False):
            x = r.get(f"{key}_seconds")
            if raw:
                return x
            return "" if x is None else f"{secs(x)} ({ratio(r.get(key + '_over_knn'))} kNN)"
        return value

    def knn(r, raw=False):
        return r.get("cgal_knn_seconds") if raw else secs(r.get("cgal_knn_seconds"))

    rows = [row("graph build", stage("graph")),
            row("normal estimation (`estimate_normals`, the default: jet fitting, global orientation)",
                stage("normal_estimation")),
            row("wavefront", stage("wavefront")),
            row("10 relaxation passes (Jacobi)", stage("relaxation")),
            row("multiresolution relaxation (10 passes per level, the default)", stage("multiresolution")),
            row("multiresolution, 5 passes per level", stage("multiresolution_5")),
            row("exact smoothest field", stage("exact"))]
    if any(r.get("polar_seconds") is not None for r in lines):
        rows.append(row("traced polar coordinates (reusing streamlines)", stage("polar")))
    rows += [row("graph + wavefront + relaxation", pipeline("pipeline")),
             row("graph + multiresolution", pipeline("multiresolution_pipeline")),
             row("graph + multiresolution, 5 passes", pipeline("multiresolution_5_pipeline")),
             row("CGAL kNN (cost unit)", knn)]
    doc.append(table(header, rows))
    doc.append(
        "The 5-pass rows are `relax_directions(graph, field, params::multiresolution(true).number_of_iterations(5))`. "
        "The normal-estimation row times the library's default (global orientation); on the sphere it runs last, "
        "the exact normals serving the other stages. `benchmark/corpus --speed` (under \"Normals\") compares it "
        "with CGAL's jet fitting and spanning tree. Polar coordinates run on the spheres up to 1M points only.")
    doc.append("![stage times against the number of points](images/scaling.png)")
    doc.append(
        "The plot shows this run's sphere inputs: `scripts/plot-scaling.sh` draws it from "
        f"`{os.path.relpath(scaling_tsv, ROOT) if scaling_tsv.startswith(ROOT) else scaling_tsv}`, which "
        "`benchmark/scaling --table` writes beside the JSON.")
    doc.append(
        "Peak resident memory over the points' own, the highest of a pipeline's stages (the 5-pass column subtracts "
        "the three other fields the benchmark holds for its comparisons), and the peak rise of the stages that take "
        "the most:")
    doc.append(table(["input", "graph + wavefront + relaxation", "graph + multiresolution, 5 passes",
                      "exact smoothest field", "normal estimation"],
                     [[scaling_name(r), per_point(r.get("pipeline_peak_bytes_per_point")),
                       per_point(r.get("multiresolution_5_pipeline_peak_bytes_per_point")),
                       per_point(r.get("exact_peak_rise_bytes_per_point")),
                       per_point(r.get("normal_estimation_peak_rise_bytes_per_point"))] for r in lines]))
    field = results.bench("field")
    if field:
        doc.append("Harmonic guidance (the umbrellas' weights on every edge, and the factor or the multigrid) rises by "
                   + span([r["harmonic_peak_rise_bytes_per_point"] for r in field], sig)
                   + f" bytes per point on `{BENCH}field`'s inputs (above).")


def python_section(results, doc):
    command = ("/usr/bin/python3 benchmark/python_overhead.py --cli build/release/examples/dirfield/dirfield "
               "--python build/release/python --data build/data")
    doc.append("## Python")
    rows = results.bench("python")
    if not rows:
        doc.append(missing(command))
        return
    doc.append(
        f"`{command}`: the module's `direction_field` against the program's `dirfield field` on the same file "
        "and options, 2 threads, medians of three runs each in its own process: the program's computing stages "
        "(all but reading, writing and its singularity count) against the module's call, and each process's "
        "peak resident memory (the module's includes the interpreter and numpy). The bunny: harmonic guidance, "
        "normals estimated; the sphere: normals given, a source and a sink at the poles. "
        "`python/tests/test_field.py` checks that both give the same numbers.")
    doc.append(table(
        ["input", "program", "module", "module / program", "program peak", "module peak", "module / program"],
        [[r["input"], secs(r["program_seconds"]), secs(r["module_seconds"]), ratio(r["module_over_program"], 3),
          sig(r["program_peak_mib"]) + " MiB", sig(r["module_peak_mib"]) + " MiB",
          ratio(r["module_peak_over_program"], 3)] for r in rows]))


def robustness_section(doc):
    doc.append("## Robustness")
    doc.append("\n".join([
        f"- `{TESTS} \"cli: each kind of bad input gets a clear error or a reported fallback\"` runs every kind of "
        "bad input through the program (empty files, one point, collinear or duplicate points, NaN or Inf "
        "coordinates, zero or NaN normals, radii too small or too large, a source with no point inside, sources "
        "without sinks, symmetry 3, malformed or truncated PLY, OFF and XYZ, unreadable exemplars, a missing output "
        "folder) and checks the exit code, the message, that no output file is left and that outputs hold no NaN. "
        "The manual's table (\"Progress, cancellation and bad input\") lists each answer.",
        "- Points or exemplar windows that repeat exactly many times: a kd-tree holds at most 24 points of one "
        "position and 128 pixels of one window and finds the rest through them (`\"kd-tree: 20,000 copies of one "
        "point answer as if all were in the tree\"`, `\"texture: windows that repeat exactly keep the kd-tree small "
        "and the similarity sets exact\"`).",
        "- Ctrl-C: `\"cli: a progress bar on a terminal, and Ctrl-C stops with exit code 130 and no output file\"` "
        "sends SIGINT at 0.2 s and 1.5 s into a 200k-point run; `\"cli: SIGTERM stops a map inside its streamline "
        "fan within a second, exit 130, no output file\"`.",
        "- `scripts/fuzz.sh [SECONDS]` fuzzes the readers (PLY, OFF, XYZ, PWN, PNG, GIMP patterns, `--directions` "
        "files) and every command's argument parsing with libFuzzer + ASan + UBSan (clang, the `fuzz` preset).",
        "- `scripts/test.sh` runs the suite under AddressSanitizer and UndefinedBehaviorSanitizer (the `asan` preset, "
        "`-Og`, without TBB), without the `[data]` and `[slow]` tests, which run in the Release suite and pass under "
        "the sanitizers when run by hand: `build/asan/test/dirfield_tests \"[data],[slow]\"`.",
    ]))


# ---------------------------------------------------------------------------------------------------------


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", default=os.path.join(ROOT, "build/bench/results.jsonl"))
    parser.add_argument("--scaling", default=os.path.join(ROOT, "build/bench/scaling.tsv"))
    parser.add_argument("--output", default=os.path.join(ROOT, "doc/results.md"))
    args = parser.parse_args()
    if not os.path.exists(args.results):
        sys.exit(f"results.py: {args.results} is missing: run scripts/bench.sh")
    results = read_results(args.results)
    doc = []
    header(results, doc)
    graph_section(results, doc)
    normals_section(results, doc)
    field_section(results, doc)
    guides_section(results, doc)
    optimum_section(results, doc)
    surface_section(results, doc)
    map_section(results, doc)
    texture_section(results, doc)
    scaling_section(results, doc, os.path.abspath(args.scaling))
    python_section(results, doc)
    robustness_section(doc)
    text = "\n\n".join(doc) + "\n"
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"results.py: wrote {args.output} from {len(results.lines)} lines of {args.results}")


if __name__ == "__main__":
    main()
