"""Running autocage on arrays: through the `autocage` executable (the mesh written to a temporary
OBJ file, the cage read back) or through the Python module. Both give the same cage: the file
holds the shortest text of each coordinate, which reads back to the same double. Every failure
raises AutocageError with one line for the user.
"""
import json
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np

ADDON_DIR = os.path.dirname(os.path.abspath(__file__))


class AutocageError(Exception):
    """A failure to show the user: the message is one line."""


def import_module():
    """The `autocage` Python module, or None if it cannot be imported."""
    try:
        import autocage
    except ImportError:
        return None
    return autocage


def find_executable(path=""):
    """`path` if given, else `autocage` on PATH, else beside the add-on (in its folder or the one
    holding it)."""
    if path:
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
        raise AutocageError(f"autocage executable not found: {path} (see the add-on's preferences)")
    found = shutil.which("autocage")
    for candidate in (os.path.join(ADDON_DIR, "autocage"),
                      os.path.join(os.path.dirname(ADDON_DIR), "autocage")):
        if not found and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            found = candidate
    if not found:
        raise AutocageError("autocage executable not found on PATH or beside the add-on "
                            "(set its path in the add-on's preferences)")
    return found


def clearance_option(clearance):
    """The add-on's clearance as autocage takes it: 0 (the property's default) is "auto"."""
    return repr(float(clearance)) if clearance > 0 else "auto"


def write_obj(path, V, F):
    with open(path, "w") as f:
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in V.tolist())
        f.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in F.tolist())


def read_obj(path):
    """The vertices and triangles of an OBJ file written by autocage."""
    V, F = [], []
    with open(path) as f:
        for line in f:
            tokens = line.split()
            if tokens and tokens[0] == "v":
                V.append([float(t) for t in tokens[1:4]])
            elif tokens and tokens[0] == "f":
                F.append([int(t.split("/")[0]) - 1 for t in tokens[1:4]])
    return np.array(V, dtype=float).reshape(-1, 3), np.array(F, dtype=np.int32).reshape(-1, 3)


def module_message(error, names):
    """The module's message with the objects' names for its arrays' ("V, F: ..." -> "Suzanne: ...",
    "CV: ..." -> "Suzanne_cage: ..."), as the executable's names them for its files'."""
    text = str(error).splitlines()[0] if str(error) else type(error).__name__
    m = re.match(r"(C?)V(, C?F)?: |(C?)F: ", text)
    if not m:
        return f"{names[0]}: {text}"
    cage = bool(m.group(1) or m.group(3))
    return f"{names[cage]}: {text[m.end():]}"


class ModuleBackend:
    """The Python module, in Blender's process."""

    name = "Python module"

    def __init__(self, module):
        self.autocage = module

    def generate(self, V, F, faces, clearance, names):
        try:
            return self.autocage.generate(V, F, faces=faces, clearance=clearance_option(clearance))
        except (ValueError, RuntimeError, OSError) as e:
            raise AutocageError(module_message(e, names)) from None

    def check(self, V, F, CV, CF, names):
        try:
            return self.autocage.check(V, F, CV, CF)
        except (ValueError, RuntimeError, OSError) as e:
            raise AutocageError(module_message(e, names)) from None


class ExecutableBackend:
    """The `autocage` executable, on files in a temporary folder."""

    name = "executable"

    def __init__(self, path):
        self.path = path

    def run(self, args, files, names):
        """Runs the executable; its one-line error names the objects (`names`) for the temporary
        `files` holding them."""
        try:
            p = subprocess.run([self.path, *args], capture_output=True, text=True)
        except OSError as e:
            raise AutocageError(f"cannot run {self.path}: {e.strerror}") from None
        if p.returncode not in (0, 1) or (p.returncode == 1 and not p.stdout):
            errors = [l for l in p.stderr.splitlines() if l.startswith("error: ")]
            message = errors[-1][len("error: "):] if errors else \
                f"{os.path.basename(self.path)} exited with code {p.returncode}"
            for f, name in zip(files, names):
                message = message.replace(f, name)
            raise AutocageError(message)
        return p

    def generate(self, V, F, faces, clearance, names):
        with tempfile.TemporaryDirectory(prefix="autocage-") as d:
            model, cage, report = (os.path.join(d, n) for n in ("model.obj", "cage.obj", "report.json"))
            write_obj(model, V, F)
            self.run(["generate", model, "-o", cage, "--report", report, "--faces", str(faces),
                      "--clearance", clearance_option(clearance)], [model, cage], names)
            CV, CF = read_obj(cage)
            with open(report) as f:
                return CV, CF, json.load(f)

    def check(self, V, F, CV, CF, names):
        with tempfile.TemporaryDirectory(prefix="autocage-") as d:
            model, cage = os.path.join(d, "model.obj"), os.path.join(d, "cage.obj")
            write_obj(model, V, F)
            write_obj(cage, CV, CF)
            p = self.run(["check", model, cage, "--json"], [model, cage], names)
            return json.loads(p.stdout)


def backend(choice, executable):
    """The backend the preferences ask for: 'EXECUTABLE', 'MODULE', or 'AUTO': the executable if
    there is one (it runs in a process of its own, with the OpenMP settings it wants; Blender's
    process has loaded OpenMP with its own), else the module if it imports."""
    if choice == "AUTO":
        try:
            return ExecutableBackend(find_executable(executable))
        except AutocageError as missing:
            module = import_module()
            if module is None:
                raise AutocageError(f"{missing} and the autocage Python module cannot be "
                                    "imported") from None
            return ModuleBackend(module)
    if choice == "MODULE":
        module = import_module()
        if module is None:
            raise AutocageError("the autocage Python module cannot be imported "
                                "(add its folder to Blender's sys.path)")
        return ModuleBackend(module)
    return ExecutableBackend(find_executable(executable))
