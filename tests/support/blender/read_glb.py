# Run by tests/core/blender_import_test.cpp as
#   blender -b --factory-startup --python read_glb.py -- <in.glb> <out.json> <fps> [<frame>,<frame>,...]
# Imports a .glb with Blender's own glTF add-on into a scene at <fps> (glTF times are seconds; Blender's importer
# turns them into frames at the scene's rate, as a user sets it before importing) and writes what a user would see:
# every mesh object's shape-key names and the keyframes (frame, value) of each key's `value` curve, and at the listed
# frames its evaluated vertices in world space, converted back to glTF's axes (Blender's +Z up is glTF's +Y).
import json
import sys

import numpy

# Blender 3.4's glTF importer still uses numpy.bool, which numpy 1.24 (Debian bookworm) removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
glb, out, fps = args[:3]
frames = [int(f) for f in args[3].split(",")] if len(args) > 3 and args[3] else []
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = int(round(float(fps)))
bpy.context.scene.render.fps_base = 1.0
bpy.ops.import_scene.gltf(filepath=glb)
scene = bpy.context.scene
result = {"fps": scene.render.fps / scene.render.fps_base, "objects": []}
for obj in bpy.data.objects:
    if obj.type != "MESH" or obj.data.shape_keys is None:
        continue
    keys = obj.data.shape_keys
    entry = {"name": obj.name, "vertices": len(obj.data.vertices),
             "shape_keys": [k.name for k in keys.key_blocks], "curves": {}}
    action = keys.animation_data.action if keys.animation_data else None
    if action:
        for fc in action.fcurves:
            if fc.data_path.startswith('key_blocks["') and fc.data_path.endswith('"].value'):
                name = fc.data_path[len('key_blocks["'):-len('"].value')]
                entry["curves"][name] = [[p.co[0], p.co[1]] for p in fc.keyframe_points]
    entry["meshes"] = {}
    for frame in frames:
        scene.frame_set(frame)
        evaluated = obj.evaluated_get(bpy.context.evaluated_depsgraph_get())
        mesh = evaluated.to_mesh()
        flat = []
        for v in mesh.vertices:
            w = evaluated.matrix_world @ v.co
            flat += [w.x, w.z, -w.y]
        evaluated.to_mesh_clear()
        entry["meshes"][str(frame)] = flat
    result["objects"].append(entry)
with open(out, "w") as f:
    json.dump(result, f)
