#!/usr/bin/env python3
"""Cage quality on the models in assets/.

Runs `autocage generate MODEL --faces N` and `autocage check MODEL CAGE --json` on each model and
prints a Markdown table beside CGAL alpha wrapping's figures (alpha = diagonal/10, offset =
diagonal/60, from docs/cage-quality.md). When BUILD/bin/autocage_alpha_wrap exists (built when CGAL
is installed), alpha wrapping also runs here on each model and its wrap goes through the same
`autocage check`, in a row of its own under ours.

usage: bench/quality.py [--faces N] [--build DIR] [-- extra generate options]
--faces 0 runs generate with its defaults (the contracted net is the cage). Times are of the whole
`generate` process: wall clock and CPU (user + system); set OMP_NUM_THREADS=1 for a figure that
the machine's other load barely moves.
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = ["bunny.obj", "cow.off", "elephant.off", "knot.off", "hand.off", "fandisk.off", "mushroom.off"]
# model: (cage faces, vol / hull, Hausdorff cage->model, seconds) of alpha wrapping, R=10, O=60
ALPHA_WRAP = {
    "bunny.obj": (214, 0.88, 0.086, 0.03), "cow.off": (192, 0.71, 0.087, 0.03),
    "elephant.off": (166, 0.78, 0.080, 0.04), "knot.off": (262, 0.80, 0.098, 0.04),
    "hand.off": (200, 1.03, 0.080, 0.03), "fandisk.off": (208, 0.86, 0.059, 0.05),
    "mushroom.off": (396, 0.56, 0.098, 0.06),
}


def fmt(x, digits=3):
    return "n/a" if x is None else f"{x:.{digits}f}"


def check(exe, model, cage):
    """`autocage check MODEL CAGE --json`: (measures, valid)."""
    chk = subprocess.run([exe, "check", model, cage, "--json"], capture_output=True, text=True)
    j = json.loads(chk.stdout)
    return j["measures"], j["valid"]


def row(name, me, valid, seconds, cpu, ref_text):
    model_faces = round(me["faces"] / me["face_ratio"])
    return (f"| {name} | {model_faces:,} | {me['faces']} | {'yes' if valid else 'NO'} | "
            f"{fmt(me['volume_ratio'], 2)} | {fmt(me['hull_volume_ratio'], 2)} | "
            f"{fmt(me['hausdorff_cage_to_model'])} | {seconds:.2f} | {cpu:.2f} | {ref_text} |")


def run_timed(cmd):
    """Runs cmd; returns (completed process, wall seconds, CPU seconds of user + system)."""
    start = time.monotonic()
    cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    run = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.monotonic() - start
    cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return run, seconds, (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)


def last_line(text):
    lines = text.strip().splitlines()
    return lines[-1] if lines else "no message"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--faces", type=int, default=300)
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("extra", nargs="*", help="more options for autocage generate")
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "autocage")
    wrapper = os.path.join(args.build, "bin", "autocage_alpha_wrap")
    if not os.path.exists(wrapper):
        wrapper = None

    print(f"`autocage generate MODEL --faces {args.faces} {' '.join(args.extra)}` then `autocage check`"
          f" ({os.cpu_count()} cores, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')},"
          f" load average {os.getloadavg()[0]:.1f} at the start)\n")
    print("| model | model faces | cage faces | valid | vol ratio | vol / hull | Hausdorff cage->model"
          " | wall s | CPU s | alpha wrap: faces, vol / hull, Hausdorff, s |")
    print("| --- | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | --- |")
    hulls, hausdorffs, all_valid = [], [], True
    ratios = []  # per model: our vol / hull over alpha wrapping's reference figure
    aw_hulls, aw_hausdorffs = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for m in MODELS:
            model = os.path.join(ROOT, "assets", m)
            cage = os.path.join(tmp, m + ".obj")
            gen, seconds, cpu = run_timed([exe, "generate", model, "-o", cage, "--faces",
                                           str(args.faces), "--no-check", *args.extra])
            ref = ALPHA_WRAP[m]
            ref_text = f"{ref[0]}, {ref[1]:.2f}, {ref[2]:.3f}, {ref[3]:.2f}"
            if gen.returncode != 0:
                all_valid = False
                print(f"| {m} | | | FAILED: {last_line(gen.stderr)} | | | | | | {ref_text} |")
            else:
                me, valid = check(exe, model, cage)
                all_valid &= valid
                hulls.append(me["hull_volume_ratio"])
                hausdorffs.append(me["hausdorff_cage_to_model"])
                ratios.append(me["hull_volume_ratio"] / ref[1])
                print(row(m, me, valid, seconds, cpu, ref_text))
            if wrapper:
                # Same model, same checker, same run: alpha wrapping's row under ours.
                wrap = os.path.join(tmp, m + ".wrap.off")
                aw, seconds, cpu = run_timed([wrapper, model, wrap])
                name = f"{m} alpha wrap"
                if aw.returncode != 0:
                    print(f"| {name} | | | FAILED: {last_line(aw.stderr)} | | | | | | {ref_text} |")
                    continue
                me, valid = check(exe, model, wrap)
                aw_hulls.append(me["hull_volume_ratio"])
                aw_hausdorffs.append(me["hausdorff_cage_to_model"])
                print(row(name, me, valid, seconds, cpu, ref_text))
    print(f"\nmedian vol / hull {statistics.median(hulls):.3f}, median Hausdorff cage->model "
          f"{statistics.median(hausdorffs):.3f} (alpha wrapping on these models: 0.80, 0.086)")
    if ratios:
        # What the other models' alpha wrapping figures (docs/cage-quality.md) would suggest.
        print(f"ours / alpha wrapping's vol / hull, per model: median {statistics.median(ratios):.2f}"
              f" (range {min(ratios):.2f}-{max(ratios):.2f})")
    if aw_hulls:
        print(f"alpha wrapping measured in this run: median vol / hull "
              f"{statistics.median(aw_hulls):.3f}, median Hausdorff cage->model "
              f"{statistics.median(aw_hausdorffs):.3f}")
    return 0 if all_valid else 1


if __name__ == "__main__":
    sys.exit(main())
