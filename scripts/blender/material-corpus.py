# The glTF material corpus: one small GLB per feature, made with Blender's own glTF exporter, so that the
# files are what a user's tool writes (not what arlight's tests would write for themselves).
#
#   blender -b --factory-startup -P scripts/blender/material-corpus.py -- OUT_DIR
#
# Needs Debian's blender and python3-numpy. Each file is a UV sphere (1 m across, smooth) with one feature:
#   base       base-colour texture (a checker)
#   normal     tangent-space normal map (bumps), exported without TANGENT: the reader makes MikkTSpace ones
#   occlusion  occlusionTexture (dark bands), through the exporter's "glTF Settings" node group
#   emissive   emissive texture times a strength of 4 (KHR_materials_emissive_strength)
#   mask       alpha from the checker, alphaMode MASK (cutoff 0.5)
#   blend      alpha 0.35, alphaMode BLEND
#   all        every one of the above but blend, on one sphere
import math
import os
import sys

import bpy

out_dir = sys.argv[sys.argv.index("--") + 1]
os.makedirs(out_dir, exist_ok=True)
N = 64  # texture size


def image(name, fn, alpha=False, colorspace="sRGB"):
    img = bpy.data.images.new(name, N, N, alpha=alpha)
    img.colorspace_settings.name = colorspace
    px = []
    for y in range(N):
        for x in range(N):
            px.extend(fn(x / (N - 1), y / (N - 1)))
    img.pixels = px
    img.file_format = "PNG"
    img.pack()
    return img


def checker(u, v):
    c = 0.9 if (int(u * 8) + int(v * 8)) % 2 else 0.15
    return (c, 0.35 + 0.5 * c, 0.2, 1.0 if c > 0.5 else 0.1)


def bumps(u, v):
    # The normal of the height field h = 0.5 sin(2 pi 6u) sin(2 pi 4v), as a tangent-space normal map.
    dx = 0.5 * 2 * math.pi * 6 * math.cos(2 * math.pi * 6 * u) * math.sin(2 * math.pi * 4 * v) / 12
    dy = 0.5 * 2 * math.pi * 4 * math.sin(2 * math.pi * 6 * u) * math.cos(2 * math.pi * 4 * v) / 12
    n = (-dx, -dy, 1.0)
    length = math.sqrt(sum(c * c for c in n))
    return tuple(0.5 + 0.5 * c / length for c in n) + (1.0,)


def bands(u, v):
    c = 0.25 if int(v * 6) % 2 else 1.0
    return (c, c, c, 1.0)


def glow(u, v):
    on = (int(u * 12) % 3 == 0)
    return (1.0, 0.5, 0.1, 1.0) if on else (0.0, 0.0, 0.0, 1.0)


def settings_group():
    # The exporter reads occlusion from a node group named "glTF Settings" with an "Occlusion" input.
    group = bpy.data.node_groups.get("glTF Settings")
    if group is None:
        group = bpy.data.node_groups.new("glTF Settings", "ShaderNodeTree")
        group.inputs.new("NodeSocketFloat", "Occlusion")
    return group


def material(name, features):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    bsdf = nt.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.8, 0.8, 0.8, 1.0)
    bsdf.inputs["Roughness"].default_value = 0.5
    tex = lambda img: (lambda n: (setattr(n, "image", img), n)[1])(nt.nodes.new("ShaderNodeTexImage"))
    if "base" in features or "mask" in features:
        t = tex(image(name + "-checker", checker, alpha=True))
        nt.links.new(t.outputs["Color"], bsdf.inputs["Base Color"])
        if "mask" in features:
            nt.links.new(t.outputs["Alpha"], bsdf.inputs["Alpha"])
            mat.blend_method = "CLIP"
            mat.alpha_threshold = 0.5
    if "normal" in features:
        t = tex(image(name + "-bumps", bumps, colorspace="Non-Color"))
        nm = nt.nodes.new("ShaderNodeNormalMap")
        nt.links.new(t.outputs["Color"], nm.inputs["Color"])
        nt.links.new(nm.outputs["Normal"], bsdf.inputs["Normal"])
    if "occlusion" in features:
        t = tex(image(name + "-bands", bands, colorspace="Non-Color"))
        sep = nt.nodes.new("ShaderNodeSeparateColor")
        g = nt.nodes.new("ShaderNodeGroup")
        g.node_tree = settings_group()
        nt.links.new(t.outputs["Color"], sep.inputs["Color"])
        nt.links.new(sep.outputs["Red"], g.inputs["Occlusion"])
    if "emissive" in features:
        t = tex(image(name + "-glow", glow))
        nt.links.new(t.outputs["Color"], bsdf.inputs["Emission"])
        bsdf.inputs["Emission Strength"].default_value = 4.0
    if "blend" in features:
        bsdf.inputs["Alpha"].default_value = 0.35
        mat.blend_method = "BLEND"
    return mat


corpus = {
    "base": ["base"],
    "normal": ["normal"],
    "occlusion": ["occlusion"],
    "emissive": ["emissive"],
    "mask": ["mask"],
    "blend": ["blend"],
    "all": ["base", "normal", "occlusion", "emissive", "mask"],
}
for name, features in corpus.items():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_uv_sphere_add(radius=0.5, segments=48, ring_count=24)
    ob = bpy.context.active_object
    bpy.ops.object.shade_smooth()
    ob.data.materials.append(material(name, features))
    path = os.path.join(out_dir, name + ".glb")
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_tangents=False)
    print("wrote", path)
