"""autocage for Blender: builds a deformation cage around the active mesh and binds the mesh to it.

Generate cage (Object menu, and the sidebar's autocage tab) runs autocage on the active mesh as
it is seen (its modifiers applied) in world coordinates, adds the cage as "<name>_cage" (a wire
object with the identity transform, so its vertices are world positions) and gives the model a
Mesh Deform modifier (or Surface Deform) bound to it: moving the cage's vertices moves the model.
Check cage validates the cage against the model (without that modifier) and shows the measures.

autocage runs as the `autocage` executable (the preferences give its path; by default it is found
on PATH or beside the add-on), or through its Python module when there is no executable.
"""

bl_info = {
    "name": "autocage",
    "author": "autocage contributors",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "View3D > Sidebar > autocage; View3D > Object",
    "description": "Builds a deformation cage around a mesh and binds the mesh to it",
    "category": "Object",
}

import json

import bpy
import numpy as np

from . import backend

MODIFIER = "autocage"  # the name of the deform modifier the add-on gives the model
CAGE_OF = "autocage_model"  # custom property of a cage object: the name of its model
CHECK = "autocage_check"  # custom property of a cage object: its last check, as JSON

DEFORMERS = [
    ("MESH_DEFORM", "Mesh Deform", "Harmonic coordinates inside the cage (the cage must be closed)"),
    ("SURFACE_DEFORM", "Surface Deform", "Each vertex follows the nearest part of the cage's surface"),
]


class AutocagePreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    backend: bpy.props.EnumProperty(
        name="Run autocage with",
        items=[("AUTO", "Automatic", "The executable if there is one, else the Python module"),
               ("MODULE", "Python module", "The autocage module (on Blender's sys.path)"),
               ("EXECUTABLE", "Executable", "The autocage executable")],
        default="AUTO")
    executable: bpy.props.StringProperty(
        name="Executable", subtype="FILE_PATH", default="",
        description="The autocage executable (empty: found on PATH or beside the add-on)")

    def draw(self, context):
        self.layout.prop(self, "backend")
        self.layout.prop(self, "executable")


def faces_property():
    return bpy.props.IntProperty(
        name="Faces", default=300, min=0, max=1000000,
        description="Face budget of the cage (0: the contracted net as it is)")


def clearance_property():
    return bpy.props.FloatProperty(
        name="Clearance", default=0.0, min=0.0, max=0.1, precision=4, step=0.01,
        description="Least cage-model distance, relative to the model's bounding-box diagonal "
                    "(0: chosen by the face budget, as autocage's --clearance auto)")


def deformer_property():
    return bpy.props.EnumProperty(name="Deformer", items=DEFORMERS, default="MESH_DEFORM")


class AutocageSettings(bpy.types.PropertyGroup):
    """What the sidebar's Generate button passes to the operator."""
    faces: faces_property()
    clearance: clearance_property()
    deformer: deformer_property()


def preferences(context):
    return context.preferences.addons[__package__].preferences


def chosen_backend(context):
    prefs = preferences(context)
    return backend.backend(prefs.backend, bpy.path.abspath(prefs.executable))


def world_arrays(obj, depsgraph):
    """The evaluated mesh of `obj` as world positions (#V x 3 float64) and triangles (#F x 3)."""
    evaluated = obj.evaluated_get(depsgraph)
    mesh = evaluated.to_mesh()
    try:
        mesh.calc_loop_triangles()
        V = np.empty(3 * len(mesh.vertices))
        mesh.vertices.foreach_get("co", V)
        F = np.empty(3 * len(mesh.loop_triangles), dtype=np.int32)
        mesh.loop_triangles.foreach_get("vertices", F)
    finally:
        evaluated.to_mesh_clear()
    M = np.array(obj.matrix_world)
    return V.reshape(-1, 3) @ M[:3, :3].T + M[:3, 3], F.reshape(-1, 3)


def undeformed_arrays(model, context):
    """world_arrays() of `model` without the deformation by its autocage modifier."""
    mod = model.modifiers.get(MODIFIER)
    shown = mod.show_viewport if mod else None
    if mod:
        mod.show_viewport = False
    try:
        return world_arrays(model, context.evaluated_depsgraph_get())
    finally:
        if mod:
            mod.show_viewport = shown


def cage_of(model):
    """The cage of `model` (the object its autocage modifier deforms by), or None."""
    mod = model.modifiers.get(MODIFIER)
    if mod is None:
        return None
    return mod.object if mod.type == "MESH_DEFORM" else mod.target


def model_and_cage(context):
    """The active object and its cage, or the active cage and its model."""
    obj = context.active_object
    if obj is None:
        raise backend.AutocageError("no active object")
    if CAGE_OF in obj and obj[CAGE_OF] in bpy.data.objects:
        return bpy.data.objects[obj[CAGE_OF]], obj
    cage = cage_of(obj)
    if cage is None:
        raise backend.AutocageError(f"{obj.name} has no autocage cage (generate one first)")
    return obj, cage


def require_mesh(obj):
    if obj is None:
        raise backend.AutocageError("no active object")
    if obj.type != "MESH":
        raise backend.AutocageError(f"{obj.name} is not a mesh object (its type is {obj.type})")


def store_cage(context, model, CV, CF):
    """The cage object "<model>_cage" holding (CV, CF): the model's earlier cage if it has one,
    else a new wire object in the model's collection."""
    name = f"{model.name}_cage"
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(CV.tolist(), [], CF.tolist())
    mesh.validate()
    mesh.update()
    cage = bpy.data.objects.get(name)
    if cage is not None and cage.get(CAGE_OF) == model.name and cage.type == "MESH":
        old = cage.data
        cage.data = mesh
        if old.users == 0:
            bpy.data.meshes.remove(old)
    else:
        cage = bpy.data.objects.new(name, mesh)
        (model.users_collection or [context.scene.collection])[0].objects.link(cage)
    cage.matrix_world = ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))
    cage.display_type = "WIRE"
    cage.hide_render = True
    cage[CAGE_OF] = model.name
    return cage


def bind(context, model, cage, deformer):
    """Gives `model` its autocage modifier, deforming by `cage`, and binds it."""
    if deformer == "MESH_DEFORM":
        mod = model.modifiers.new(MODIFIER, "MESH_DEFORM")
        mod.object = cage
        bind_operator, bound = bpy.ops.object.meshdeform_bind, lambda: mod.is_bound
    else:
        mod = model.modifiers.new(MODIFIER, "SURFACE_DEFORM")
        mod.target = cage
        bind_operator, bound = bpy.ops.object.surfacedeform_bind, lambda: mod.is_bound
    with context.temp_override(object=model, active_object=model):
        bind_operator(modifier=mod.name)
    context.view_layer.update()
    if not bound():
        model.modifiers.remove(mod)
        raise backend.AutocageError(f"{model.name}: the {mod.type.replace('_', ' ').lower()} "
                                    f"modifier did not bind to {cage.name}")
    return mod


def check_summary(check):
    if not check["valid"]:
        return f"not valid: {check['reason']}"
    m = check["measures"]
    hull = m["hull_volume_ratio"]
    return f"valid: {m['faces']} faces" + (f", volume to hull {hull:.3f}" if hull is not None else "")


class OBJECT_OT_autocage_generate(bpy.types.Operator):
    """Build a cage around the active mesh and bind the mesh to it"""
    bl_idname = "object.autocage_generate"
    bl_label = "Generate cage"
    bl_options = {"REGISTER", "UNDO"}

    faces: faces_property()
    clearance: clearance_property()
    deformer: deformer_property()

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT"

    def execute(self, context):
        try:
            model = context.active_object
            require_mesh(model)
            run = chosen_backend(context)
            V, F = undeformed_arrays(model, context)
            names = [model.name, f"{model.name}_cage"]
            CV, CF, report = run.generate(V, F, self.faces, self.clearance, names)
            old = model.modifiers.get(MODIFIER)
            if old is not None:
                model.modifiers.remove(old)
            cage = store_cage(context, model, CV, CF)
            bind(context, model, cage, self.deformer)
        except backend.AutocageError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        except Exception as e:  # never a traceback in the user's face
            self.report({"ERROR"}, f"autocage: {type(e).__name__}: {e}")
            return {"CANCELLED"}
        if "check" in report:
            cage[CHECK] = json.dumps(report["check"])
        self.report({"INFO"}, f"{cage.name}: {len(CF)} faces ({run.name}); "
                              f"{check_summary(report['check']) if 'check' in report else ''}")
        return {"FINISHED"}


class OBJECT_OT_autocage_check(bpy.types.Operator):
    """Validate the active model's cage (or the active cage) and show its measures"""
    bl_idname = "object.autocage_check"
    bl_label = "Check cage"

    @classmethod
    def poll(cls, context):
        return context.mode == "OBJECT"

    def execute(self, context):
        try:
            model, cage = model_and_cage(context)
            require_mesh(model)
            require_mesh(cage)
            run = chosen_backend(context)
            # The model as the cage was made for: without the deformation by the cage.
            V, F = undeformed_arrays(model, context)
            CV, CF = world_arrays(cage, context.evaluated_depsgraph_get())
            check = run.check(V, F, CV, CF, [model.name, cage.name])
        except backend.AutocageError as e:
            self.report({"ERROR"}, str(e))
            return {"CANCELLED"}
        except Exception as e:  # never a traceback in the user's face
            self.report({"ERROR"}, f"autocage: {type(e).__name__}: {e}")
            return {"CANCELLED"}
        cage[CHECK] = json.dumps(check)
        self.report({"INFO"} if check["valid"] else {"WARNING"},
                    f"{cage.name}: {check_summary(check)}")
        return {"FINISHED"}


def draw_check(layout, check):
    box = layout.box()
    box.label(text="Valid" if check["valid"] else f"Not valid: {check['reason']}",
              icon="CHECKMARK" if check["valid"] else "ERROR")
    m = check["measures"]
    rows = [("Faces", m["faces"], "{}"), ("Vertices", m["vertices"], "{}"),
            ("Volume / model", m["volume_ratio"], "{:.3f}"),
            ("Volume / hull", m["hull_volume_ratio"], "{:.3f}"),
            ("Hausdorff cage>model", m["hausdorff_cage_to_model"], "{:.4f}"),
            ("Hausdorff model>cage", m["hausdorff_model_to_cage"], "{:.4f}"),
            ("Min distance", m["min_distance_relative"], "{:.5f}"),
            ("Min angle", m["min_angle_deg"], "{:.1f}°")]
    col = box.column(align=True)
    for label, value, fmt in rows:
        if value is not None:
            row = col.split(factor=0.6)
            row.label(text=label)
            row.label(text=fmt.format(value))
    for c in check["checks"]:
        if c["status"] != "passed":
            col.label(text=f"{c['name']}: {c['status']} {c['detail']}", icon="DOT")


class VIEW3D_PT_autocage(bpy.types.Panel):
    bl_label = "autocage"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "autocage"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.autocage
        col = layout.column()
        col.prop(settings, "faces")
        col.prop(settings, "clearance")
        col.prop(settings, "deformer", text="")
        op = col.operator(OBJECT_OT_autocage_generate.bl_idname, icon="MOD_MESHDEFORM")
        op.faces, op.clearance, op.deformer = settings.faces, settings.clearance, settings.deformer
        col.operator(OBJECT_OT_autocage_check.bl_idname, icon="CHECKMARK")
        obj = context.active_object
        cage = None
        if obj is not None:
            cage = obj if CAGE_OF in obj else cage_of(obj)
        if cage is not None and CHECK in cage:
            layout.label(text=f"Last check of {cage.name}:")
            draw_check(layout, json.loads(cage[CHECK]))


def draw_object_menu(self, context):
    self.layout.separator()
    self.layout.operator(OBJECT_OT_autocage_generate.bl_idname)
    self.layout.operator(OBJECT_OT_autocage_check.bl_idname)


CLASSES = (AutocagePreferences, AutocageSettings, OBJECT_OT_autocage_generate,
           OBJECT_OT_autocage_check, VIEW3D_PT_autocage)


def register():
    for cls in CLASSES:
        bpy.utils.register_class(cls)
    bpy.types.Scene.autocage = bpy.props.PointerProperty(type=AutocageSettings)
    bpy.types.VIEW3D_MT_object.append(draw_object_menu)


def unregister():
    bpy.types.VIEW3D_MT_object.remove(draw_object_menu)
    del bpy.types.Scene.autocage
    for cls in reversed(CLASSES):
        bpy.utils.unregister_class(cls)
