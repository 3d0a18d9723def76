# Blender's MikkTSpace tangents as a reference for arlight's (libs/io/src/Tangents.cpp).
#
#   blender -b --factory-startup -P scripts/blender/tangent-reference.py -- OUT.gltf
#
# Needs Debian's blender and python3-numpy (its glTF exporter imports numpy). Writes OUT.gltf with its
# buffer beside it (OUT.bin): a triangulated, smooth-shaded Suzanne whose UVs are mirrored on the -X half (triangles of both orientations meet at the
# mirror line) and whose ear has faces collapsed to one UV point (no texture area), exported with Blender's
# TANGENT. Triangulated before the tangents are computed: Blender's MikkTSpace on quads averages the two
# halves of a quad, which a glTF reader (always triangles) cannot reproduce. The test
# (MeshIO.MikkTSpaceMatchesBlender) recomputes the tangents from the file's positions, normals and UVs.
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.mesh.primitive_monkey_add(size=1.0, calc_uvs=True)
ob = bpy.context.active_object
bpy.ops.object.shade_smooth()
ob.modifiers.new("triangulate", "TRIANGULATE")
bpy.ops.object.modifier_apply(modifier="triangulate")
me = ob.data
uv = me.uv_layers.active.data
collapsed = 0
for poly in me.polygons:
    centre = poly.center
    for li in poly.loop_indices:
        if centre.x < 0.0:
            uv[li].uv.x = 1.0 - uv[li].uv.x  # mirrored: these triangles flip orientation
        if centre.x > 0.6 and centre.z > 0.1:
            uv[li].uv = (0.25, 0.25)  # no texture area: MikkTSpace's "group with any"
    if centre.x > 0.6 and centre.z > 0.1:
        collapsed += 1
print("triangles", len(me.polygons), "collapsed in UV", collapsed)
bpy.ops.export_scene.gltf(filepath=out, export_format="GLTF_SEPARATE", export_tangents=True,
                          export_materials="NONE")
