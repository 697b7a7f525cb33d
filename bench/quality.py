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

With --equal-faces, the programs are compared at the same face count, one table per budget
(--budgets, default 100 300 1000): ours (`generate --faces N`); with --baseline DIR, the autocage
in DIR/bin or DIR the same way; CGAL's alpha wrapping with alpha bisected until its face count is
within 10 % of N (offset = alpha / 30); and lazy_cage (`--qslim --grid 64`) when --lazycage names
its executable (default: $LAZYCAGE or /work/lazycage/lazycage, when it exists). Every cage goes
through `autocage check MODEL CAGE --json`; each cell is vol / hull, Hausdorff cage->model (of the
diagonal), smallest angle (degrees), largest aspect ratio and the whole process's seconds (the
median of --repeat runs, the programs taking turns). --models gives other model files; --turn SEED
turns each model by 23-57 degrees about a random axis first (seeded), so that the shell's voxels
and the bounding boxes meet the same shapes at other angles.

usage: bench/quality.py --equal-faces [--budgets N ...] [--models FILE ...] [--repeat R]
                        [--turn SEED] [--baseline DIR] [--lazycage EXE] [--build DIR]
                        [-- extra generate options]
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


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


class Program:
    """One way of making a cage of about N faces: `command(model, out, n)` gives the command line,
    `suffix` the cage file's extension."""

    def __init__(self, name, command, suffix):
        self.name, self.command, self.suffix = name, command, suffix


def wrap_faces(wrapper, model, ratio, tmp):
    """Alpha wrapping's face count at alpha = diagonal / ratio, offset = alpha / 30."""
    out = os.path.join(tmp, "probe.off")
    run = subprocess.run([wrapper, model, out, "--alpha-ratio", f"{ratio:.6g}", "--offset-ratio",
                          f"{30 * ratio:.6g}"], capture_output=True, text=True)
    if run.returncode != 0:
        return None
    for line in run.stdout.splitlines():
        if line.startswith("faces "):
            return int(line.split()[1])
    return None


def bisect_alpha(wrapper, model, n, tmp, cache):
    """The ratio diagonal / alpha at which alpha wrapping gives n faces within 10 %: bisection in
    log space (the face count grows with the ratio). Remembered in `cache` by (model, n)."""
    key = f"{os.path.abspath(model)}:{n}"
    if key in cache:
        return cache[key]
    lo, hi = None, None
    ratio, best = 10.0, None
    for _ in range(24):
        faces = wrap_faces(wrapper, model, ratio, tmp)
        if faces is None:
            break
        if best is None or abs(faces - n) < abs(best[1] - n):
            best = (ratio, faces)
        if abs(faces - n) <= 0.1 * n:
            break
        if faces < n:
            lo = ratio
        else:
            hi = ratio
        ratio = (lo * hi) ** 0.5 if lo and hi else (ratio * 2 if hi is None else ratio / 2)
    cache[key] = best[0] if best else None
    return cache[key]


def turned_copies(models, seed, out_dir):
    """Each model turned by 23-57 degrees about a random axis (NumPy's generator seeded with
    `seed`), written as OFF into out_dir: the same shapes, met by the shell's voxels and the
    bounding boxes at other angles."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import numpy as np
    from scaling import read_mesh
    rng = np.random.default_rng(seed)
    out = []
    for m in models:
        V, F = read_mesh(m)
        V, F = np.asarray(V, dtype=np.float64), np.asarray(F)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0.4, 1.0)
        K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        R = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K  # Rodrigues
        path = os.path.join(out_dir, os.path.splitext(os.path.basename(m))[0] + "_turned.off")
        with open(path, "w") as f:
            f.write(f"OFF\n{len(V)} {len(F)} 0\n")
            f.writelines("%.9g %.9g %.9g\n" % tuple(p) for p in V @ R.T)
            f.writelines("3 %d %d %d\n" % tuple(t) for t in F)
        out.append(path)
    return out


def equal_faces(args, exe):
    wrapper = os.path.join(args.build, "bin", "autocage_alpha_wrap")
    lazycage = args.lazycage or os.environ.get("LAZYCAGE", "/work/lazycage/lazycage")
    models = args.models or [os.path.join(ROOT, "assets", m) for m in MODELS]
    turned_dir = tempfile.TemporaryDirectory() if args.turn is not None else None
    if turned_dir:
        models = turned_copies(models, args.turn, turned_dir.name)
    programs = [Program("autocage", lambda m, o, n: [exe, "generate", m, "-o", o, "--faces", str(n),
                                                     "--no-check", *args.extra], ".obj")]
    if args.baseline:
        base = os.path.join(args.baseline, "bin", "autocage")
        base = base if os.path.exists(base) else os.path.join(args.baseline, "autocage")
        programs.append(Program("baseline", lambda m, o, n: [base, "generate", m, "-o", o, "--faces",
                                                             str(n), "--no-check"], ".obj"))
    ratios = {}
    if os.path.exists(wrapper):
        programs.append(Program("alpha wrap", lambda m, o, n: [
            wrapper, m, o, "--alpha-ratio", f"{ratios[(m, n)]:.6g}", "--offset-ratio",
            f"{30 * ratios[(m, n)]:.6g}"], ".off"))
    if os.path.exists(lazycage):
        programs.append(Program("lazy_cage", lambda m, o, n: [lazycage, m, o, "--faces", str(n),
                                                              "--qslim", "--grid", "64"], ".obj"))
    cache = {}
    if args.alpha_cache and os.path.exists(args.alpha_cache):
        cache = json.load(open(args.alpha_cache))
    print(f"Same face count: {', '.join(p.name for p in programs)} "
          f"({os.cpu_count()} cores, OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}, "
          f"load average {os.getloadavg()[0]:.1f} at the start, median of {args.repeat} runs, "
          f"taking turns; `generate` options: {' '.join(args.extra) or 'none'})\n")
    all_valid = True
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.budgets:
            results = {}  # (model, program) -> (measures, valid, seconds) or an error text
            for m in models:
                if os.path.exists(wrapper):
                    ratios[(m, n)] = bisect_alpha(wrapper, m, n, tmp, cache)
                times = {p.name: [] for p in programs}
                outs = {}
                for k in range(args.repeat):
                    order = programs if k % 2 == 0 else programs[::-1]
                    for p in order:
                        if p.name == "alpha wrap" and ratios[(m, n)] is None:
                            continue
                        out = os.path.join(tmp, p.name.replace(" ", "_") + p.suffix)
                        run, seconds, _ = run_timed(p.command(m, out, n))
                        times[p.name].append(seconds)
                        if run.returncode != 0 and not (p.name == "lazy_cage" and os.path.exists(out)):
                            outs[p.name] = "FAILED: " + last_line(run.stderr)
                        elif k == 0:
                            keep = os.path.join(tmp, "keep_" + p.name.replace(" ", "_") + p.suffix)
                            os.replace(out, keep)
                            outs[p.name] = keep
                for p in programs:
                    o = outs.get(p.name)
                    if o is None or o.startswith("FAILED"):
                        results[(m, p.name)] = o or "not run"
                        if p.name == "autocage":
                            all_valid = False
                        continue
                    me, valid = check(exe, m, o)
                    if p.name == "autocage":
                        all_valid &= valid and me["faces"] == n - n % 2
                    results[(m, p.name)] = (me, valid, median(times[p.name]))
            print_budget(n, models, programs, results)
            sys.stdout.flush()
    if args.alpha_cache:
        json.dump(cache, open(args.alpha_cache, "w"), indent=1)
    return 0 if all_valid else 1


def print_budget(n, models, programs, results):
    print(f"**{n} faces** (each cell: faces, vol / hull, Hausdorff cage->model, min angle deg, "
          f"max aspect ratio, seconds; `!` marks an invalid cage)\n")
    print("| model | " + " | ".join(p.name for p in programs) + " |")
    print("| --- |" + " --- |" * len(programs))
    columns = {p.name: [] for p in programs}
    for m in models:
        cells = []
        for p in programs:
            r = results[(m, p.name)]
            if isinstance(r, str):
                cells.append(r)
                continue
            me, valid, seconds = r
            columns[p.name].append((me, seconds))
            cells.append(f"{me['faces']}, {fmt(me['hull_volume_ratio'])}, "
                         f"{fmt(me['hausdorff_cage_to_model'], 4)}, {fmt(me['min_angle_deg'], 1)}, "
                         f"{fmt(me['max_aspect_ratio'], 1)}, {seconds:.3f}{'' if valid else ' !'}")
        print(f"| {os.path.splitext(os.path.basename(m))[0]} | " + " | ".join(cells) + " |")
    cells = []
    for p in programs:
        c = columns[p.name]
        if not c:
            cells.append("")
            continue
        get = lambda key: median([me[key] for me, _ in c])
        cells.append(f"{fmt(get('hull_volume_ratio'))}, {fmt(get('hausdorff_cage_to_model'), 4)}, "
                     f"{fmt(get('min_angle_deg'), 1)}, {fmt(get('max_aspect_ratio'), 1)}, "
                     f"{median([s for _, s in c]):.3f}")
    print("| median | " + " | ".join(cells) + " |")
    if "alpha wrap" in columns and columns["alpha wrap"] and columns["autocage"]:
        ours = median([s for _, s in columns["autocage"]])
        theirs = median([s for _, s in columns["alpha wrap"]])
        print(f"\nratio of median seconds, autocage / alpha wrap: {ours / theirs:.2f}")
    print()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--faces", type=int, default=300)
    ap.add_argument("--equal-faces", action="store_true",
                    help="compare the programs at the same face counts (see above)")
    ap.add_argument("--budgets", type=int, nargs="+", default=[100, 300, 1000])
    ap.add_argument("--models", nargs="+", metavar="MODEL", help="these model files (--equal-faces)")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each program (--equal-faces)")
    ap.add_argument("--turn", type=int, metavar="SEED",
                    help="each model turned about a random axis first, seeded (--equal-faces)")
    ap.add_argument("--baseline", help="another build of autocage to compare with (--equal-faces)")
    ap.add_argument("--lazycage", help="lazy_cage's executable (--equal-faces)")
    ap.add_argument("--alpha-cache", help="a JSON file that keeps the bisected alphas between runs")
    ap.add_argument("--build", default=os.environ.get("BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("extra", nargs="*", help="more options for autocage generate")
    args = ap.parse_args()
    exe = os.path.join(args.build, "bin", "autocage")
    if args.equal_faces:
        return equal_faces(args, exe)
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
