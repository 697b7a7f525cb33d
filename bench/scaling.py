#!/usr/bin/env python3
"""How autocage scales with the model's size.

Subdivides assets/bunny.obj (or --asset NAME: another of assets/) 1:4 up to LEVELS times (the
bunny: 3.7k -> 14.7k -> 59k -> 235k -> 940k -> 3.8M -> 15M faces; fandisk.off at level 5: 13.3M),
each written as binary PLY (as scans come), runs `autocage generate MODEL -o CAGE
--faces N --report R.json` on each, and prints a Markdown table of faces against the time of each
stage (from the report; model: preparing the model and building its BVH), the time outside them
(reading the model, writing the cage, the process's start and end), the whole process's wall time
and its peak memory (max resident set size). When BUILD/bin/autocage_alpha_wrap exists (built when
CGAL is installed), CGAL's alpha wrapping (alpha = diagonal/10, offset = diagonal/60) also runs on
each model and the table gains its face count, its whole process's wall time and the ratio of ours
to it.

With --models, the given model files are measured instead, a row each; with --repeat R, each
program runs R times per model and the fastest run is shown. The programs take turns (ours, then
alpha wrapping, then the other way round), so that a change in the machine's load falls on all,
and with R > 1 the ratio of their median times is shown too. With --baseline DIR, the autocage of
another build (DIR/bin/autocage, say the previous commit's) takes its turns as well, and the
table gains the ratio of our median time to its.

usage: bench/scaling.py [--levels 4] [--first-level 0] [--asset bunny.obj] [--faces 300]
                        [--models FILE ...] [--repeat R] [--build DIR] [--baseline DIR]
                        [-- GENERATE OPTIONS...]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
except ImportError:
    sys.exit("bench/scaling.py needs NumPy (Debian's python3-numpy, scripts/deps.sh): "
             "run it with /usr/bin/python3")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_obj(path):
    """The vertices (#V x 3 float64) and the triangles (#F x 3 int32, polygons fanned) of an OBJ."""
    V, F = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                V.append(tuple(float(x) for x in p[1:4]))
            elif p[0] == "f":
                idx = [int(x.split("/")[0]) - 1 for x in p[1:]]
                for k in range(1, len(idx) - 1):
                    F.append((idx[0], idx[k], idx[k + 1]))
    return np.array(V, dtype=np.float64), np.array(F, dtype=np.int32)


def read_off(path):
    """The vertices and the triangles (polygons fanned) of an OFF, as read_obj gives them."""
    with open(path) as f:
        words = [w for line in f for w in line.split("#")[0].split()]
    if words[0] != "OFF":
        sys.exit(f"{path}: not an OFF file")
    nv, nf = int(words[1]), int(words[2])
    at = 4
    V = np.array(words[at:at + 3 * nv], dtype=np.float64).reshape(nv, 3)
    at += 3 * nv
    F = []
    for _ in range(nf):
        n = int(words[at])
        idx = [int(x) for x in words[at + 1:at + 1 + n]]
        at += 1 + n
        for k in range(1, n - 1):
            F.append((idx[0], idx[k], idx[k + 1]))
    return V, np.array(F, dtype=np.int32)


def read_mesh(path):
    return read_off(path) if path.endswith(".off") else read_obj(path)


def subdivide(V, F):
    """1:4 midpoint subdivision of NumPy arrays V (#V x 3) and F (#F x 3): each edge's midpoint
    once, numbered after the vertices in the order of the sorted edges."""
    nv = len(V)
    edges = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    keys, side = np.unique(edges[:, 0].astype(np.int64) * nv + edges[:, 1], return_inverse=True)
    V = np.concatenate([V, 0.5 * (V[keys // nv] + V[keys % nv])])
    ab, bc, ca = (side.reshape(3, -1) + nv).astype(np.int32)
    a, b, c = F.T
    return V, np.concatenate([np.stack(t, axis=1) for t in
                              ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])


def write_ply(path, V, F):
    """Binary little-endian PLY: double coordinates, faces as uchar-counted int lists (the
    reader's short path), as scans come."""
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(V)}\nproperty double x\nproperty double y\nproperty double z\n"
              f"element face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n")
    faces = np.empty(len(F), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"], faces["i"] = 3, F
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(np.ascontiguousarray(V, dtype="<f8").tobytes())
        f.write(faces.tobytes())


def read_off_face_count(path):
    with open(path) as f:
        counts = [line.split() for line in f if line.strip() and not line.startswith("#")][1]
    return int(counts[1])


def run_measured(cmd, out_dir):
    """Runs cmd; returns (exit code, last line of stderr, wall seconds, peak memory in KB). The
    peak is this one child's (wait4), so processes run before it do not mask it."""
    err_path = os.path.join(out_dir, "stderr.txt")
    with open(err_path, "w") as err:
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.monotonic() - start
    proc.returncode = os.waitstatus_to_exitcode(status)
    lines = open(err_path).read().strip().splitlines()
    return proc.returncode, lines[-1] if lines else "no message", wall, usage.ru_maxrss


def asset_levels(asset, levels, tmp, first=0):
    """Yields (label, path) for assets/ASSET subdivided first..levels times (4x the faces each
    time), written as binary PLY; each is removed once measured."""
    V, F = read_mesh(os.path.join(ROOT, "assets", asset))
    stem = os.path.splitext(asset)[0]
    for level in range(levels + 1):
        if level > 0:
            V, F = subdivide(V, F)
        if level < first:
            continue
        model = os.path.join(tmp, f"{stem}{level}.ply")
        write_ply(model, V, F)
        yield f"{len(F):,}", model
        os.remove(model)


class Best:
    """The runs of one command: the one with the least wall time (a shared machine only ever slows
    a run down), with the JSON `report` that run wrote (None if it wrote none), and every run's
    wall time."""

    def __init__(self, cmd, tmp, report=None):
        self.cmd, self.tmp, self.report = cmd, tmp, report
        self.run, self.json, self.walls = None, None, []

    def once(self):
        run = run_measured(self.cmd, self.tmp)
        self.walls.append(run[2])
        if self.run is None or run[2] < self.run[2]:
            self.run = run
            exists = self.report and os.path.exists(self.report)
            self.json = json.load(open(self.report)) if exists else None
        if self.report and os.path.exists(self.report):
            os.remove(self.report)

    def median(self):
        w = sorted(self.walls)
        return 0.5 * (w[(len(w) - 1) // 2] + w[len(w) // 2])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", type=int, default=4,
                    help="subdivisions of the asset, up to 6 for the bunny (15M faces)")
    ap.add_argument("--asset", default="bunny.obj", help="the model of assets/ subdivided")
    ap.add_argument("--first-level", type=int, default=0, help="the smallest level measured")
    ap.add_argument("--faces", type=int, default=300)
    ap.add_argument("--models", nargs="+", metavar="MODEL",
                    help="these model files instead of the subdivided asset")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each program per model; the fastest is shown")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--baseline", metavar="DIR",
                    help="another build whose autocage takes turns with ours (ratio of medians)")
    ap.add_argument("extra", nargs="*", help="more options for autocage generate (after --)")
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "autocage")
    base_exe = os.path.join(args.baseline, "bin", "autocage") if args.baseline else None
    wrapper = os.path.join(args.build, "bin", "autocage_alpha_wrap")
    if not os.path.exists(wrapper):
        wrapper = None
    aw_columns = ["alpha wrap faces", "alpha wrap s", "ratio (ours/alpha wrap)"] if wrapper else []
    if wrapper and args.repeat > 1:
        aw_columns.append("ratio of medians")
    if base_exe:
        aw_columns += ["baseline s", "ratio of medians (ours/baseline)"]
    # The stages a run with these options takes, from a first run on the smallest model.
    what = "MODEL" if args.models else os.path.splitext(args.asset)[0].upper() + "_k"
    print(f"`autocage generate {what} --faces {args.faces}{''.join(' ' + e for e in args.extra)}` "
          f"({os.cpu_count()} cores, "
          f"OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}, "
          f"load average {os.getloadavg()[0]:.1f} at the start"
          + (f", best of {args.repeat} runs" if args.repeat > 1 else "") + ")"
          + (f", beside `autocage_alpha_wrap {what}` (CGAL, alpha = diagonal/10, offset = "
             "diagonal/60, one thread)" if wrapper else "")
          + (f" and the baseline `{base_exe}`" if base_exe else "") + "\n")
    stages = None
    with tempfile.TemporaryDirectory() as tmp:
        models = ([(os.path.basename(m), m) for m in args.models] if args.models
                  else asset_levels(args.asset, args.levels, tmp, args.first_level))
        for label, model in models:
            cage, report = os.path.join(tmp, "cage.obj"), os.path.join(tmp, "report.json")
            generate = ["generate", model, "-o", cage, "--faces", str(args.faces), *args.extra]
            ours = Best([exe, *generate, "--report", report], tmp, report)
            theirs = Best([wrapper, model, os.path.join(tmp, "wrap.off")], tmp) if wrapper else None
            base = Best([base_exe, *generate], tmp) if base_exe else None
            programs = [b for b in (ours, theirs, base) if b]
            for k in range(args.repeat):
                for b in (programs if k % 2 == 0 else programs[::-1]):
                    b.once()
            (code, error, wall, peak), r = ours.run, ours.json
            if code != 0 or r is None:
                print(f"| {label} | FAILED: {error} |")
                continue
            by_name = {e["name"]: e for e in r["stages"]}
            if stages is None:
                stages = [e["name"] for e in r["stages"]]
                print(f"| {'model' if args.models else 'model faces'} | " +
                      " | ".join(f"{s} s" for s in stages) +
                      " | outside s | process wall s | peak memory MB | cage faces | valid |" +
                      "".join(f" {c} |" for c in aw_columns))
                print("| ---: " * (len(stages) + 6 + len(aw_columns)) + "|")
            extra_text = ""
            if wrapper:
                aw_code, aw_error, aw_wall, _ = theirs.run
                if aw_code != 0:
                    extra_text = f" FAILED: {aw_error} |" + " |" * (3 if args.repeat > 1 else 2)
                else:
                    aw_faces = read_off_face_count(os.path.join(tmp, "wrap.off"))
                    extra_text = f" {aw_faces} | {aw_wall:.2f} | {wall / aw_wall:.2f} |"
                    if args.repeat > 1:
                        extra_text += f" {ours.median() / theirs.median():.2f} |"
            if base:
                extra_text += f" {base.run[2]:.2f} | {ours.median() / base.median():.3f} |"
            times = [by_name.get(s, {}).get("seconds", 0.0) for s in stages]
            valid = r.get("check", {}).get("valid", False)
            faces = r["stages"][-1]["faces"] if r["stages"][-1]["name"] == "cage" else "?"
            print(f"| {label} | " + " | ".join(f"{t:.3f}" for t in times) +
                  f" | {wall - sum(times):.2f} | {wall:.2f} | {peak / 1024:.0f} | {faces} |"
                  f" {'yes' if valid else 'NO'} |" +
                  extra_text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
