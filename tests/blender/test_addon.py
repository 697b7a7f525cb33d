"""The Blender add-on, headless:

  blender -b --factory-startup --python-exit-code 1 --python test_addon.py -- \\
      ADDON AUTOCAGE_EXE [PYTHON_MODULE_DIR]

ADDON: the add-on's zip (as Blender's "Install add-on" takes it) or the folder holding
autocage_blender/.

Generates a cage for a transformed torus (world coordinates), checks that the bound model stays
put with the cage at rest and moves where the cage is moved (Mesh Deform and Surface Deform),
that the Python module and the executable make the same cage, and that failures are error
reports (no executable, a model autocage refuses, an object that is no mesh), never tracebacks.
Any failed assertion ends the script with an exception, which --python-exit-code turns into
Blender's exit code.
"""
import json
import os
import shutil
import sys
import tempfile
import zipfile

import addon_utils
import bpy
import numpy as np

ADDON, EXE, *MODULE_DIR = sys.argv[sys.argv.index("--") + 1:]
if ADDON.endswith(".zip"):
    unpacked = tempfile.TemporaryDirectory(prefix="autocage-addon-")
    zipfile.ZipFile(ADDON).extractall(unpacked.name)
    ADDON = unpacked.name
sys.path.insert(0, ADDON)
sys.path[1:1] = MODULE_DIR


def fail_enable(error):
    raise RuntimeError(f"the add-on did not enable: {error}")


addon_utils.enable("autocage_blender", default_set=True, handle_error=fail_enable)
prefs = bpy.context.preferences.addons["autocage_blender"].preferences
failures = []
errors = []  # every error an operator reported


def expect(condition, what):
    print(("ok    " if condition else "FAIL  ") + what)
    if not condition:
        failures.append(what)


def make_model(name):
    """A torus (1152 faces) placed, turned and stretched, active and alone in the selection."""
    bpy.ops.object.select_all(action="DESELECT")
    bpy.ops.mesh.primitive_torus_add(major_radius=1.0, minor_radius=0.35, location=(2, -1, 0.5),
                                     rotation=(0.4, 0.3, 1.0))
    obj = bpy.context.active_object
    obj.scale = (1.5, 1.0, 0.7)
    obj.name = name
    bpy.context.view_layer.update()
    return obj


def world_positions(obj, evaluated):
    """The world positions of obj's vertices, before (evaluated=False) or after its modifiers."""
    source = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()) if evaluated else obj
    mesh = source.to_mesh() if evaluated else source.data
    P = np.empty(3 * len(mesh.vertices))
    mesh.vertices.foreach_get("co", P)
    if evaluated:
        source.to_mesh_clear()
    M = np.array(obj.matrix_world)
    return P.reshape(-1, 3) @ M[:3, :3].T + M[:3, 3]


def set_cage_positions(cage, P):
    cage.data.vertices.foreach_set("co", P.astype(np.float32).ravel())
    cage.data.update()
    bpy.context.view_layer.update()


def call(operator, **properties):
    """(result, error message): Blender turns an operator's error report into RuntimeError."""
    try:
        return operator(**properties), ""
    except RuntimeError as e:
        errors.append(str(e))
        return None, str(e)


def generate_and_deform(name, deformer):
    """Generates, binds, and moves the cage's end where x is largest (world): the model's end
    moves with it and its far end stays."""
    model = make_model(name)
    result, error = call(bpy.ops.object.autocage_generate, faces=200, clearance=0.005,
                         deformer=deformer)
    expect(result == {"FINISHED"}, f"{name}: generate finished ({error})")
    cage = bpy.data.objects.get(f"{name}_cage")
    expect(cage is not None, f"{name}: the cage object is {name}_cage")
    mod = model.modifiers.get("autocage")
    expect(mod is not None and mod.type == deformer and mod.is_bound,
           f"{name}: a bound {deformer} modifier")
    target = mod.object if deformer == "MESH_DEFORM" else mod.target
    expect(target == cage, f"{name}: the modifier deforms by the cage")

    rest = world_positions(model, evaluated=False)
    C = world_positions(cage, evaluated=False)
    expect(np.abs(world_positions(model, True) - rest).max() < 1e-5,
           f"{name}: at rest the evaluated model is the model (to 1e-5)")
    # The cage wraps the model where the model is in the world, and closely.
    lo, hi = rest.min(axis=0), rest.max(axis=0)
    diagonal = np.linalg.norm(hi - lo)
    expect((C.min(axis=0) < lo).all() and (C.max(axis=0) > hi).all() and
           np.abs(C.min(axis=0) - lo).max() < 0.1 * diagonal and
           np.abs(C.max(axis=0) - hi).max() < 0.1 * diagonal,
           f"{name}: the cage's box holds the model's world box, within 0.1 of the diagonal")

    cx = C[:, 0]
    moved_end = cx > cx.max() - 0.2 * (cx.max() - cx.min())
    d = np.array([0.0, 0.0, 0.25 * diagonal])
    moved = C.copy()
    moved[moved_end] += d
    set_cage_positions(cage, moved)
    D = world_positions(model, True) - rest
    x = rest[:, 0]
    near = x > x.max() - 0.05 * (x.max() - x.min())
    far = x < x.min() + 0.3 * (x.max() - x.min())
    along = D[near] @ d / np.linalg.norm(d) ** 2
    cosine = (D[near] @ d) / (np.linalg.norm(D[near], axis=1) * np.linalg.norm(d) + 1e-30)
    expect(near.sum() > 10 and along.min() > 0.5 and cosine.min() > 0.9,
           f"{name}: the model's end moved with the cage's ({near.sum()} vertices, at least "
           f"{along.min():.2f} of the move, cosine at least {cosine.min():.3f})")
    expect(np.linalg.norm(D[far], axis=1).max() < 0.1 * np.linalg.norm(d),
           f"{name}: its far end moved little "
           f"({np.linalg.norm(D[far], axis=1).max() / np.linalg.norm(d):.3f} of the move)")
    set_cage_positions(cage, C)
    expect(np.abs(world_positions(model, True) - rest).max() < 1e-5,
           f"{name}: the cage back at rest puts the model back (to 1e-5)")
    return model, cage


prefs.backend, prefs.executable = "EXECUTABLE", EXE
model, cage = generate_and_deform("Ring", "MESH_DEFORM")
result, error = call(bpy.ops.object.autocage_check)
check = json.loads(cage.get("autocage_check", "{}"))
expect(result == {"FINISHED"} and check.get("valid") is True and
       check["measures"]["faces"] == len(cage.data.polygons),
       f"check: the cage is valid, with its measures ({error})")
generate_and_deform("RingSurface", "SURFACE_DEFORM")

from autocage_blender import backend as addon_backend  # noqa: E402

expect(isinstance(addon_backend.backend("AUTO", EXE), addon_backend.ExecutableBackend),
       "automatic: the executable when there is one")
if MODULE_DIR:
    expect(isinstance(addon_backend.backend("AUTO", "/nonexistent/autocage"),
                      addon_backend.ModuleBackend), "automatic: else the Python module")
    prefs.backend = "MODULE"
    _, module_cage = generate_and_deform("RingModule", "MESH_DEFORM")
    expect(np.array_equal(world_positions(module_cage, False), world_positions(cage, False)),
           "the Python module's cage is the executable's")

if "unpacked" in globals():
    # With no path in the preferences and none on PATH, the executable beside the add-on.
    os.environ["PATH"] = "/usr/bin:/bin"
    if shutil.which("autocage") is None:
        os.symlink(os.path.abspath(EXE), os.path.join(unpacked.name, "autocage"))
        prefs.backend, prefs.executable = "EXECUTABLE", ""
        make_model("Beside")
        result, error = call(bpy.ops.object.autocage_generate, faces=200, clearance=0.005)
        expect(result == {"FINISHED"} and np.array_equal(
            world_positions(bpy.data.objects["Beside_cage"], False), world_positions(cage, False)),
            f"the executable beside the add-on makes the cage ({error})")

# Failures are error reports, one line each, with no traceback and nothing left behind.
for backend in ["EXECUTABLE"] + (["MODULE"] if MODULE_DIR else []):
    prefs.backend = backend
    bpy.ops.object.select_all(action="DESELECT")
    mesh = bpy.data.meshes.new("Point")
    mesh.from_pydata([(1, 1, 1)] * 3, [], [(0, 1, 2)])
    point = bpy.data.objects.new("Point", mesh)
    bpy.context.scene.collection.objects.link(point)
    bpy.context.view_layer.objects.active = point
    result, error = call(bpy.ops.object.autocage_generate, faces=100)
    expect(error.strip() == "Error: Point: all 1 faces are degenerate (zero area)",
           f"{backend}: a model autocage refuses is its one-line error ({error.strip()})")
    expect("Point_cage" not in bpy.data.objects and not point.modifiers,
           f"{backend}: and nothing is added")
    bpy.data.objects.remove(point)

prefs.backend, prefs.executable = "EXECUTABLE", "/nonexistent/autocage"
make_model("Lonely")
result, error = call(bpy.ops.object.autocage_generate, faces=100)
expect(error.strip() == "Error: autocage executable not found: /nonexistent/autocage "
       "(see the add-on's preferences)", f"no executable: an error report ({error.strip()})")
expect("Lonely_cage" not in bpy.data.objects and not bpy.data.objects["Lonely"].modifiers,
       "no executable: nothing added")
result, error = call(bpy.ops.object.autocage_check)
expect(error.strip() == "Error: Lonely has no autocage cage (generate one first)",
       f"check with no cage: an error report ({error.strip()})")

bpy.ops.object.empty_add()
result, error = call(bpy.ops.object.autocage_generate)
expect(error.strip() == "Error: Empty is not a mesh object (its type is EMPTY)",
       f"not a mesh: an error report ({error.strip()})")

expect(len(errors) >= 5 and not any("Traceback" in e or e.count("\n") > 1 for e in errors),
       f"{len(errors)} error reports, each one line, no traceback")
if failures:
    raise SystemExit(f"{len(failures)} failed: " + "; ".join(failures))
print("all passed")
