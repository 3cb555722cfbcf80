# Run by tests/core/blender_rig_test.cpp as
#   blender -b --factory-startup --python make_rig.py -- <rig folder of OBJs> <out.glb> <smooth|flat>
# Makes a rig the way a user's Blender would: one mesh object from the folder's neutral OBJ (the file whose name
# contains "neutral"), a shape key per other OBJ (named by its stem), OBJ's +Y up turned into Blender's +Z up as the
# OBJ importer does, smooth or flat shading, then Blender's own glTF exporter writes a .glb with the shape keys as
# morph targets (or, for an <out> ending in .fbx, its FBX exporter writes them as blend shapes). The OBJs are parsed here (v and f lines) so the vertex order is the file's.
import os
import sys

import numpy

# Blender 3.4's glTF add-on still uses numpy.bool, which numpy 1.24 (Debian bookworm) removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
folder, out, shading = args[:3]


def read_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "v":
                x, y, z = (float(c) for c in p[1:4])
                verts.append((x, -z, y))  # OBJ +Y up -> Blender +Z up
            elif p[0] == "f":
                faces.append([int(c.split("/")[0]) - 1 for c in p[1:]])
    return verts, faces


objs = sorted(f for f in os.listdir(folder) if f.lower().endswith(".obj"))
neutral = next(f for f in objs if "neutral" in f.lower())
poses = [f for f in objs if f != neutral]
bpy.ops.wm.read_factory_settings(use_empty=True)
verts, faces = read_obj(os.path.join(folder, neutral))
mesh = bpy.data.meshes.new("face")
mesh.from_pydata(verts, [], faces)
mesh.update()
for poly in mesh.polygons:
    poly.use_smooth = shading == "smooth"
obj = bpy.data.objects.new("face", mesh)
bpy.context.scene.collection.objects.link(obj)
obj.shape_key_add(name="Basis")
for pose in poses:
    pv, _ = read_obj(os.path.join(folder, pose))
    key = obj.shape_key_add(name=os.path.splitext(pose)[0])
    for i, co in enumerate(pv):
        key.data[i].co = co
if out.lower().endswith(".fbx"):
    # Blender's FBX exporter with its defaults (shape keys become BlendShape channels).
    bpy.ops.export_scene.fbx(filepath=out, use_selection=False, object_types={"MESH"}, bake_anim=False)
else:
    bpy.ops.export_scene.gltf(filepath=out, export_format="GLB", export_morph=True, export_morph_normal=False,
                              export_yup=True, export_animations=False)
print("make_rig.py: wrote %s (%d vertices, %d shape keys, %s)" % (out, len(verts), len(poses), shading))
