#!/usr/bin/env python3
"""Runs `autocage generate` and `autocage check` on every mesh of a folder and tells, for each
and in total: valid, refused (with the reason), not valid (the check's reason), crashed, timed out,
its time and its faces. For a collection of unknown meshes (a public data set, hostile files): the
program must give each a valid cage or a clear one-line refusal, in bounded time.

usage: bench/survey.py [DIR] [--faces N] [--timeout S] [--build DIR] [--hostile]
                       [--random N [--seed S]] [--expect-all-valid [--allow-refused]]

The meshes are the files of DIR (not its subfolders) that autocage reads: .obj, .off, .stl, .ply,
.gltf, .glb. With --hostile, the hostile models of tests/cli/hostile_models.py are made in a
temporary folder and surveyed after DIR's; with --random N, N random ones of
bench/random_models.py (seed S). Exit status: 0 when no mesh crashed or timed out (and, with
--expect-all-valid, every one got a valid cage at the budget, or with --allow-refused that or a
clear refusal), 1 otherwise.

Outcomes: "valid" (generate wrote a cage of the budget's faces, or one fewer for an odd budget,
and check passed it), "off budget" (the same, with another face count), "refused" (generate
exited 2: bad input, with its one-line reason), "not valid" (generate exited 1: the cage it made
failed its check, or check did not pass the cage written), "crashed" (killed by a signal, or
another exit code), "timed out" (generate or check ran past --timeout seconds).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EXTENSIONS = (".obj", ".off", ".stl", ".ply", ".gltf", ".glb")


def faces_of(stderr):
    """The model's face count from generate's load line ("load: PATH, V vertices, F faces")."""
    for line in stderr.splitlines():
        if line.startswith("load: "):
            return int(line.rsplit(" faces", 1)[0].rsplit(", ", 1)[1])
    return None


def cage_faces_of(stderr):
    """The cage's face count from generate's last line ("wrote PATH: V vertices, F faces ...")."""
    for line in reversed(stderr.splitlines()):
        if line.startswith("wrote "):
            return int(line.split(" vertices, ", 1)[1].split(" faces", 1)[0])
    return None


def last_error(stderr):
    lines = [l for l in stderr.strip().splitlines() if l.startswith("error: ")]
    return lines[-1][len("error: "):] if lines else (stderr.strip().splitlines() or [""])[-1]


def run(cmd, timeout):
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                           timeout=timeout)
        return p.returncode, p.stderr, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
        return None, err, time.monotonic() - start


def survey_one(exe, model, faces, timeout, tmp):
    """(outcome, reason, seconds, model faces) for one mesh."""
    cage = os.path.join(tmp, "cage.obj")
    if os.path.exists(cage):
        os.remove(cage)
    code, err, seconds = run([exe, "generate", model, "-o", cage, "--faces", str(faces)], timeout)
    nf = faces_of(err)
    made = cage_faces_of(err)
    if code is None:
        return "timed out", f"generate ran past {timeout:g} s", seconds, nf
    if code == 2:
        return "refused", last_error(err), seconds, nf
    if code == 1:
        return "not valid", last_error(err), seconds, nf
    if code != 0:
        return "crashed", f"generate exit {code}: {last_error(err)}", seconds, nf
    if not os.path.exists(cage):
        return "crashed", "generate exited 0 but wrote no cage", seconds, nf
    code, err, check_seconds = run([exe, "check", model, cage], timeout)
    seconds += check_seconds
    if code is None:
        return "timed out", f"check ran past {timeout:g} s", seconds, nf
    if code == 1:
        return "not valid", "check: " + last_error(err), seconds, nf
    if code != 0:
        return "crashed", f"check exit {code}: {last_error(err)}", seconds, nf
    if made != faces - faces % 2:
        return "off budget", f"{made} faces", seconds, nf
    return "valid", "", seconds, nf


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", nargs="?")
    ap.add_argument("--faces", type=int, default=300)
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--hostile", action="store_true",
                    help="also the hostile models of tests/cli/hostile_models.py, made here")
    ap.add_argument("--random", type=int, default=0, metavar="N",
                    help="also N random models of bench/random_models.py, made here")
    ap.add_argument("--seed", type=int, default=1, help="the random models' seed")
    ap.add_argument("--expect-all-valid", action="store_true",
                    help="exit 1 unless every mesh got a valid cage at the budget")
    ap.add_argument("--allow-refused", action="store_true",
                    help="with --expect-all-valid, a mesh refused as bad input counts as well")
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "autocage")
    with tempfile.TemporaryDirectory() as tmp:
        models = sorted(os.path.join(args.dir, f) for f in os.listdir(args.dir)
                        if f.lower().endswith(EXTENSIONS)
                        and os.path.isfile(os.path.join(args.dir, f))) if args.dir else []
        if args.hostile:
            hostile = os.path.join(tmp, "hostile")
            subprocess.run([sys.executable, os.path.join(ROOT, "tests", "cli", "hostile_models.py"),
                            hostile, "--assets", os.path.join(ROOT, "assets")], check=True)
            models += sorted(os.path.join(hostile, f) for f in os.listdir(hostile))
        if args.random > 0:
            made = os.path.join(tmp, "random")
            subprocess.run([sys.executable, os.path.join(ROOT, "bench", "random_models.py"), made,
                            "--count", str(args.random), "--seed", str(args.seed)], check=True)
            models += sorted(os.path.join(made, f) for f in os.listdir(made))
        print(f"`autocage generate MODEL --faces {args.faces}` then `autocage check MODEL CAGE`, "
              f"timeout {args.timeout:g} s each\n")
        print("| mesh | faces | outcome | seconds | reason |")
        print("| --- | ---: | --- | ---: | --- |")
        counts, total = {}, 0.0
        for model in models:
            outcome, reason, seconds, nf = survey_one(exe, model, args.faces, args.timeout, tmp)
            counts[outcome] = counts.get(outcome, 0) + 1
            total += seconds
            print(f"| {os.path.basename(model)} | {nf if nf is not None else '?'} | {outcome} | "
                  f"{seconds:.2f} | {reason} |", flush=True)
        order = ["valid", "off budget", "refused", "not valid", "crashed", "timed out"]
        print(f"\n{len(models)} meshes in {total:.1f} s: " +
              ", ".join(f"{counts.get(o, 0)} {o}" for o in order))
    bad = counts.get("crashed", 0) + counts.get("timed out", 0)
    if args.expect_all_valid:
        bad += len(models) - counts.get("valid", 0)
        if args.allow_refused:
            bad -= counts.get("refused", 0)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
