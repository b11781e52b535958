"""Benchmark: the Python module against the dirfield program on the same input and options.

For the bunny (harmonic guidance from a source on the head to a sink under the feet, normals estimated) and
1M uniform unit-sphere samples (normals given, a source and a sink at the poles), both read from the same
file, it times the field's computation three times each way: the program's stages from --report (all but
reading, writing and the singularities it also counts) and the module's `direction_field` call. Each run is a child process, so its peak
resident memory (GNU time's) is its own. One JSON line per input: the median times, their ratio, both peaks
and their ratio.

    /usr/bin/python3 benchmark/python_overhead.py --cli build/release/examples/dirfield/dirfield \
        --python build/release/python --data build/data [--quick]
"""
import argparse
import json
import os
import pathlib
import platform
import statistics
import subprocess
import sys
import tempfile

import numpy as np

CHILD = r"""
import json, sys, time
import dirfield
path, threads, options = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
points, normals = dirfield.read_points(path)
start = time.perf_counter()
field = dirfield.direction_field(points, normals, threads=threads, **options)
print(time.perf_counter() - start)
"""


def run_child(args, env=None):
    """Runs a child process to its end: its standard output and its own peak resident memory (KiB), which
    GNU time measures (a child forked from this process would count this process's pages too)."""
    with tempfile.NamedTemporaryFile("r") as peak:
        out = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", peak.name, *args], check=True,
                             stdout=subprocess.PIPE, text=True, env=env).stdout
        return out, int(peak.read().split()[-1])


def run_program(cli, path, options, work):
    """The program's computing time (its stages but read and write) and its peak memory."""
    report = work / "report.json"
    args = [cli, "field", str(path), str(work / "out.ply"), "--threads", "2", "--report", str(report)]
    for kind in ("sources", "sinks"):
        for (x, y, z), r in options.get(kind, []):
            args += ["--" + kind[:-1], f"{x!r},{y!r},{z!r},{r!r}"]
    if options.get("guide"):
        args += ["--guide", options["guide"]]
    _, peak = run_child(args)
    stages = json.loads(report.read_text())["stages_seconds"]
    return sum(s for name, s in stages.items() if name not in ("read", "write", "singularities")), peak


def run_module(python_path, path, options):
    env = dict(os.environ, PYTHONPATH=str(python_path))
    out, peak = run_child([sys.executable, "-c", CHILD, str(path), "2", json.dumps(options)], env)
    return float(out), peak


def machine():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.machine()


def write_sphere(path, n, seed):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(n, 3))
    p /= np.linalg.norm(p, axis=1, keepdims=True)
    np.savetxt(path, np.hstack([p, p]), fmt="%.9g")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cli", required=True)
    parser.add_argument("--python", required=True, help="the folder holding the dirfield package")
    parser.add_argument("--data", required=True)
    parser.add_argument("--quick", action="store_true", help="100k sphere samples instead of 1M")
    parser.add_argument("--repeats", type=int, default=3)
    a = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        n = 100_000 if a.quick else 1_000_000
        sphere = work / "sphere.xyz"
        write_sphere(sphere, n, 1)
        cases = [
            ("bunny", pathlib.Path(a.data) / "meshes" / "bunny00.off",
             {"sources": [((-0.33, 0.296, 0.13), 0.05)], "sinks": [((-0.26, -0.49, 0.0), 0.05)], "guide": "harmonic"}),
            ("sphere 1M" if n == 1_000_000 else f"sphere {n // 1000}k", sphere,
             {"sources": [((0, 0, 1), 0.1)], "sinks": [((0, 0, -1), 0.1)]}),
        ]
        for name, path, options in cases:
            program = [run_program(a.cli, path, options, work) for _ in range(a.repeats)]
            module = [run_module(a.python, path, options) for _ in range(a.repeats)]
            seconds_program = statistics.median(t for t, _ in program)
            seconds_module = statistics.median(t for t, _ in module)
            peak_program = max(m for _, m in program)
            peak_module = max(m for _, m in module)
            print(json.dumps({
                "benchmark": "python", "machine": machine(), "input": name,
                "threads": 2, "program_seconds": seconds_program, "module_seconds": seconds_module,
                "module_over_program": seconds_module / seconds_program,
                "program_peak_mib": peak_program / 1024, "module_peak_mib": peak_module / 1024,
                "module_peak_over_program": peak_module / peak_program,
            }), flush=True)


if __name__ == "__main__":
    main()
