#!/usr/bin/env python3
"""Measures `lanes render` across MPI ranks on this machine (loopback) and checks the model.

Usage: tools/mpi_scaling.py [--build DIR] [--shared DIR] [--runs N]

Renders the bundled Cornell box (path tracer) and, when ../shared/scenes is there, the
dragon-normals yardstick as 1 process x 2 threads, 2 ranks x 1 thread and 2 ranks x 2 threads
(the last with both tile dispatches, rank 0's messages and the shared MPI counter), alternating
the configurations run by run, and prints the Markdown section that
tools/perf_report.py puts in docs/performance.md: wall-clock times (mpirun, load, build,
render, gather and writing included), efficiency against one process, the load balance, and the
model of docs/distributed.md against what was measured. Each configuration's image is checked
to be the single-process one byte for byte.

Only the standard library: Debian's /usr/bin/python3 runs it as it is.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Open MPI refuses to run as root (as CI and containers do) unless told twice.
MPI_ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")

# (label, ranks, threads per rank, extra mpirun arguments, extra lanes arguments)
UNBOUND = ["--oversubscribe", "--bind-to", "none"]
CONFIGS = [
    ("1 process x 2 threads", 1, 2, [], []),
    ("1 process x 1 thread", 1, 1, [], []),
    ("2 ranks x 1 thread", 2, 1, [], []),
    # Unbound, so that each rank's two threads may use both cores (mpirun binds a rank to one
    # core by default when there are as many ranks as cores).
    ("2 ranks x 2 threads", 2, 2, UNBOUND, []),
    # Where rank 0's MPI thread competes with its render threads for the cores, a rank that
    # takes its tiles from the shared counter does not wait for that thread to answer.
    ("2 ranks x 2 threads, counter", 2, 2, UNBOUND, ["--tile-dispatch", "counter"]),
]


def run(cmd, env=None):
    """Runs cmd, returns (stdout, seconds); a failure stops the script with its output."""
    start = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    seconds = time.perf_counter() - start
    if p.returncode != 0:
        sys.exit(f"mpi-scaling: '{' '.join(cmd)}' failed ({p.returncode}):\n{p.stdout[-1000:]}{p.stderr[-2000:]}")
    return p.stdout, seconds


def render_command(lanes, mpirun, scene, ranks, threads, extra, lanes_extra, out_dir, tag):
    out = os.path.join(out_dir, tag + ".exr")
    stats = os.path.join(out_dir, tag + ".json")
    cmd = [lanes, "render", scene, "--threads", str(threads), "-o", out, "--quiet", "--stats-json", stats] + lanes_extra
    if ranks > 1:
        cmd = [mpirun, "-np", str(ranks)] + extra + cmd
    return cmd, out, stats


def shown(cmd):
    """A command as the reader types it from the repository root."""
    words = []
    for w in cmd:
        if os.path.isabs(w):
            r = os.path.relpath(w, ROOT)
            w = os.path.basename(w) if w.endswith((".exr", ".json")) else ("mpirun" if w.endswith("mpirun") else r)
        words.append(w)
    return " ".join(words)


def measure(lanes, mpirun, scene, runs, out_dir):
    """Every configuration `runs` times, alternating; per configuration the walls and stats."""
    results = {label: {"wall": [], "stats": [], "cmd": None} for label, *_ in CONFIGS}
    reference = None
    for r in range(runs):
        for label, ranks, threads, extra, lanes_extra in CONFIGS:
            tag = f"{label.replace(' ', '_').replace(',', '')}_{r}"
            cmd, out, stats = render_command(lanes, mpirun, scene, ranks, threads, extra, lanes_extra, out_dir, tag)
            print("mpi-scaling: " + shown(cmd), file=sys.stderr, flush=True)
            _, seconds = run(cmd, env=MPI_ENV)
            with open(out, "rb") as f:
                image = f.read()
            if reference is None:
                reference = image
            elif image != reference:
                sys.exit(f"mpi-scaling: {label} rendered another image than one process: a bug")
            with open(stats) as f:
                results[label]["stats"].append(json.load(f))
            results[label]["wall"].append(seconds * 1000)
            results[label]["cmd"] = cmd
            os.remove(out)
            os.remove(out[:-4] + ".png")
    return results


def median(values):
    return statistics.median(values) if values else float("nan")


def pingpong(pingpong_exe, mpirun, tile_bytes):
    """The time rank 0 spends receiving one tile-sized message that comes as tiles come, while
    each rank's core is busy as a 1-thread rank's is (a thread reading memory beside it)."""
    out, _ = run([mpirun, "-np", "2", pingpong_exe, "--busy", "1", str(tile_bytes)], env=MPI_ENV)
    return json.loads(out.strip().splitlines()[-1])["sizes"][-1]["receive_us"]


def scene_section(name, scene, results, tile_us, startup_ms):
    """Markdown rows for one scene, and the model check's rows."""
    base = median(results["1 process x 2 threads"]["wall"])
    rows = []
    for label, ranks, threads, _, _ in CONFIGS:
        r = results[label]
        s = r["stats"]
        wall = median(r["wall"])
        balance = median([x.get("load_balance", 1.0) for x in s]) if ranks > 1 else None
        rows.append(f"| {name} | {label} | {wall:.0f} ms | {median([x['load_ms'] for x in s]):.0f} | "
                    f"{median([x['build_ms'] for x in s]):.0f} | {median([x['render_ms'] for x in s]):.0f} ms | "
                    f"{base / wall:.2f} | " + (f"{balance:.3f}" if balance else "–") + " |")
    # The model of docs/distributed.md for 2 ranks x 1 thread on this machine, from the
    # one-process single-thread run and the point-to-point figures.
    one = results["1 process x 1 thread"]
    two = results["2 ranks x 1 thread"]
    one_wall = median(one["wall"])
    load1, build1 = median([x["load_ms"] for x in one["stats"]]), median([x["build_ms"] for x in one["stats"]])
    render1 = median([x["render_ms"] for x in one["stats"]])
    process = one_wall - load1 - build1 - render1  # exec, writing the images and the statistics
    tiles = median([x["gathered_tiles"] for x in two["stats"]])
    tile_bytes = median([x["gathered_bytes"] / max(x["gathered_tiles"], 1) for x in two["stats"]])
    measured_tile_us = median([1000 * x["gather_ms"] / max(x["gathered_tiles"], 1) for x in two["stats"]])
    measured_gather = median([x["gather_ms"] for x in two["stats"]])
    model_gather = tiles * tile_us / 1000
    model_wall = startup_ms + process + load1 + build1 + render1 / 2 + model_gather
    measured_wall = median(two["wall"])
    scene_bytes = sum(os.path.getsize(os.path.join(os.path.dirname(scene), f))
                      for f in os.listdir(os.path.dirname(scene)) if f.endswith((".obj", ".xml")))
    width, height = one["stats"][0]["width"], one["stats"][0]["height"]
    inputs = (render1, load1, build1, startup_ms, process, tile_bytes, scene_bytes, 2)
    check = [
        (name, "one tile to rank 0", f"{tile_us:.1f} µs ({tile_bytes:.0f} B)", f"{measured_tile_us:.1f} µs"),
        (name, "frame gather at rank 0", f"{model_gather:.2f} ms ({tiles:.0f} tiles)", f"{measured_gather:.2f} ms"),
        (name, "whole command, 2 ranks x 1 thread",
         f"{model_wall:.0f} ms = {startup_ms:.0f} start + {process:.0f} process + {load1:.0f} load + "
         f"{build1:.0f} build + {render1 / 2:.0f} render/2 + {model_gather:.1f} gather",
         f"{measured_wall:.0f} ms"),
    ]
    summary = (f"{name}: 2 ranks x 1 thread against 1 process x 2 threads",
               f"{base / median(two['wall']):.2f} efficiency")
    return rows, check, summary, shown(results["2 ranks x 1 thread"]["cmd"]), (width, height, inputs)


# Links for the projection (docs/distributed.md): payload bandwidth in MB/s and one-way latency in
# µs, the usual figures for TCP over Gigabit and 10-Gigabit Ethernet.
LINKS = [("1 GbE", 117.0, 50.0), ("10 GbE", 1170.0, 10.0)]
FRAME_4K = (3840, 2160)
TILE = 32


def projection(name, width, height, inputs):
    """docs/distributed.md's model for a 4k frame of the scene on N nodes of this machine."""
    render1, load1, build1, startup, process, tile_bytes, scene_bytes, threads = inputs
    pixels = FRAME_4K[0] * FRAME_4K[1]
    work = render1 * pixels / (width * height)  # one thread's render of the 4k frame, ms
    tiles = ((FRAME_4K[0] + TILE - 1) // TILE) * ((FRAME_4K[1] + TILE - 1) // TILE)
    frame_bytes = tiles * tile_bytes
    md = [f"Projected for a 3840x2160 frame of the {name} scene ({tiles} tiles of {tile_bytes:.0f} B: "
          f"{frame_bytes / 1e6:.0f} MB to gather at rank 0) on N nodes of this machine ({threads} threads each). "
          f"One thread renders the frame in {work / 1000:.1f} s (the measured 1-thread render phase, scaled by "
          f"pixels). The scene's {scene_bytes / 1e6:.0f} MB reach the nodes from one file server on the same "
          "link (what lanes does: N·S/β), or would by a tree broadcast from rank 0 (⌈log₂N⌉·S/β). "
          "T(N) = start + spread + load + build + max(work/(N·threads), tiles·(α + tile/β)) + process; "
          "efficiency = T(1) / (N·T(N)).", "",
          "| nodes | " + " | ".join(f"{l}: T(N) | {l}: efficiency | {l}: efficiency with a broadcast"
                                   for l, *_ in LINKS) + " |",
          "|---|" + "---|---|---|" * len(LINKS)]
    for n in (1, 2, 4, 8, 16, 32, 64):
        cells = []
        for _, mb_per_s, alpha_us in LINKS:
            def t(nodes, broadcast):
                # One node alone reads its own disk and gathers nothing over the network.
                hops = max(1, math.ceil(math.log2(nodes))) if broadcast else nodes
                spread = hops * scene_bytes / (mb_per_s * 1e3) if nodes > 1 else 0.0
                gather = tiles * (alpha_us / 1e3 + tile_bytes / (mb_per_s * 1e3)) if nodes > 1 else 0.0
                return startup + spread + load1 + build1 + max(work / (nodes * threads), gather) + process
            cells += [f"{t(n, False) / 1000:.2f} s", f"{t(1, False) / (n * t(n, False)):.2f}",
                      f"{t(1, True) / (n * t(n, True)):.2f}"]
        md.append(f"| {n} | " + " | ".join(cells) + " |")
    return md + [""]


def scaling_section(build, shared, runs):
    """The Markdown lines of docs/performance.md's distributed section, and summary rows."""
    lanes = os.path.join(build, "lanes")
    pingpong_exe = os.path.join(build, "lanes_mpi_pingpong")
    mpirun = shutil.which("mpirun")
    if not mpirun or not os.access(pingpong_exe, os.X_OK):
        return (["## Distributed rendering", "",
                 "Not measured: this build has no MPI (install libopenmpi-dev and openmpi-bin, rebuild).", ""], [])
    scenes = [("Cornell box, path_mis, 512², 64 spp", os.path.join(ROOT, "scenes", "cornell", "cornell.xml"))]
    dragon = os.path.join(shared, "scenes", "dragon", "dragon-normals.xml")
    if os.path.isfile(dragon):
        scenes.append(("dragon-normals, 768², 32 spp", dragon))
    tmp = tempfile.mkdtemp(prefix="lanes-mpi-")
    md = ["## Distributed rendering", "",
          f"`/usr/bin/python3 tools/mpi_scaling.py --runs {runs}`: each scene rendered in every configuration "
          f"{runs} time(s), alternating; medians. Wall is the whole command as a user runs it (mpirun and MPI "
          "start-up, every rank loading and building, rendering, gathering the tiles at rank 0, writing). "
          "Efficiency is the 1-process, 2-thread wall over the configuration's (both use the machine's 2 cores; "
          "2 ranks x 2 threads oversubscribe them). The counter row takes tiles from the shared MPI counter "
          "(`--tile-dispatch counter`) instead of asking rank 0 for each. Every configuration's EXR was checked to be the "
          "single-process one byte for byte. The command of a 2-rank run, e.g.: ", ""]
    rows, checks, summary, projections = [], [], [], []
    try:
        startup_ms = pingpong_startup(pingpong_exe, mpirun)
        first_cmd = None
        for name, scene in scenes:
            results = measure(lanes, mpirun, scene, runs, tmp)
            two = results["2 ranks x 1 thread"]["stats"]
            tile_bytes = int(median([x["gathered_bytes"] / max(x["gathered_tiles"], 1) for x in two]))
            tile_us = pingpong(pingpong_exe, mpirun, tile_bytes)
            r, c, s, cmd, model = scene_section(name, scene, results, tile_us, startup_ms)
            projections.append((name.split(",")[0], model))
            rows += r
            checks += c
            summary.append((s[0], s[1], "[distributed](docs/performance.md#distributed-rendering)"))
            first_cmd = first_cmd or cmd
        md += [f"`{first_cmd}`", "",
               "| scene | configuration | wall | load ms | build ms | render phase | efficiency | load balance |",
               "|---|---|---|---|---|---|---|---|"] + rows + [""]
        md += ["### The model against loopback", "",
               "docs/distributed.md's terms for 2 ranks x 1 thread, computed from the single-thread one-process "
               "run, `mpirun -np 2 build/lanes_mpi_pingpong --busy 1 BYTES` (the time rank 0 spends receiving a "
               "tile-sized message that comes as tiles come, each rank's core shared with a thread reading memory "
               f"as a render thread does) and the start-up of an MPI job that does nothing ({startup_ms:.0f} ms), beside what the render "
               "measured (rank 0's time receiving tiles, in --stats-json).", "",
               "| scene | term | model | measured |", "|---|---|---|---|"]
        md += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in checks] + [""]
        md += ["### Projected to N nodes", ""]
        for name, (width, height, inputs) in projections:
            md += projection(name, width, height, inputs)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return md, summary


def pingpong_startup(pingpong_exe, mpirun):
    """Median wall of `mpirun -np 2 lanes_mpi_pingpong --startup-only`: the MPI job start-up."""
    times = []
    for _ in range(3):
        _, seconds = run([mpirun, "-np", "2", pingpong_exe, "--startup-only"], env=MPI_ENV)
        times.append(seconds * 1000)
    return median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--shared", default=os.environ.get("LANES_SHARED_DIR", os.path.join(ROOT, "..", "shared")))
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    md, summary = scaling_section(args.build, args.shared, args.runs)
    print("\n".join(md))
    for row in summary:
        print(" | ".join(row), file=sys.stderr)


if __name__ == "__main__":
    main()
