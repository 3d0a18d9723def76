# Contact shadows on a shadow-catching ground, path traced by Cycles: the reference arlight's AR shadow is held
# against (libs/render/tests/CyclesShadowTests.cpp, docs/ar.md#contact-shadows-against-a-path-tracer).
#
#   blender -b --factory-startup -P scripts/blender/shadow-reference.py -- OUT_DIR [SCENE ...]
#
# For each scene: OUT_DIR/NAME/scene.json (arlight's scene: the probe, the model placed with fit off, the
# camera, a catcher ground) and OUT_DIR/NAME/reference.exr, 320 x 180, half float, whose RGB is Cycles' shadow
# catcher pass (what multiplies the plate: 1 where the object takes no light from the ground) and whose alpha is
# the object's coverage. Cycles: 512 samples, 8 bounces, no denoising, the film transparent; the object a
# diffuse albedo of 0.8; the probe the world at strength 1 (arlight's lat-long: the image centre faces +X,
# +Y up; Blender is +Z up, arlight (x, y, z) is Blender (x, -z, y), and Cycles' lat-long then agrees).
import json
import math
import os
import sys

import bpy
from mathutils import Matrix, Vector

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ASSETS = os.path.join(ROOT, "assets")
W, H = 320, 180

# name: probe, model, its largest side (m), turn about +Y (degrees), where it stands (x, z), the camera.
SCENES = {
    "city-bunny": dict(probe="city.exr", model="bunny.obj", size=0.4, turn=30, at=(0.0, 0.0),
                       camera=((0.9, 0.75, 1.1), (0.0, 0.1, 0.0)), fov=40),
    "sunset-bunny": dict(probe="sunset.exr", model="bunny.obj", size=0.4, turn=-60, at=(0.0, 0.0),
                          camera=((-0.6, 0.8, 1.4), (0.2, 0.05, -0.2)), fov=45),
    "apartment-suzanne": dict(probe="apartment.exr", model="suzanne.obj", size=0.35, turn=20, at=(0.0, 0.0),
                              camera=((0.5, 0.7, 1.0), (0.0, 0.1, 0.0)), fov=40),
    "studio-suzanne": dict(probe="studio.exr", model="suzanne.obj", size=0.35, turn=-30, at=(0.0, 0.0),
                           camera=((-0.7, 0.9, 0.9), (0.0, 0.1, 0.0)), fov=40),
}


def read_obj(path):
    verts, faces = [], []
    for line in open(path):
        p = line.split()
        if not p:
            continue
        if p[0] == "v":
            verts.append(tuple(float(c) for c in p[1:4]))
        elif p[0] == "f":
            idx = [int(c.split("/")[0]) for c in p[1:]]
            idx = [i - 1 if i > 0 else len(verts) + i for i in idx]
            for k in range(1, len(idx) - 1):
                faces.append((idx[0], idx[k], idx[k + 1]))
    return verts, faces


def placed(s, verts):
    """arlight's model matrix with fit on (Scene.cpp), standing on y = 0: world vertices, and the keys."""
    lo = [min(v[i] for v in verts) for i in range(3)]
    hi = [max(v[i] for v in verts) for i in range(3)]
    side = max(hi[i] - lo[i] for i in range(3))
    k = s["size"] / side
    centre = [0.5 * (lo[i] + hi[i]) for i in range(3)]
    y = k * (centre[1] - lo[1])  # the lowest point on the ground
    position = (s["at"][0], y, s["at"][1])
    a = math.radians(s["turn"])
    out = []
    for v in verts:
        x, yy, z = ((v[i] - centre[i]) * k for i in range(3))
        out.append((math.cos(a) * x + math.sin(a) * z + position[0], yy + position[1],
                    -math.sin(a) * x + math.cos(a) * z + position[2]))
    return out, position


def blender(p):
    return Vector((p[0], -p[2], p[1]))


def build(name, s, out_dir):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 512
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 8
    scene.cycles.seed = 1
    scene.render.resolution_x, scene.render.resolution_y = W, H
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.view_settings.view_transform = "Standard"

    world = bpy.data.worlds.new("probe")
    scene.world = world
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    env = nodes.new("ShaderNodeTexEnvironment")
    env.image = bpy.data.images.load(os.path.join(ASSETS, "hdri", s["probe"]))
    # Cycles' lat-long: u = 0.5 - atan2(y, x) / (2 pi) of the Blender direction (x, y, z) = arlight's
    # (x, -z, y), so u = 0.5 + atan2(z, x) / (2 pi) in arlight's terms: arlight's convention as it is.
    links.new(env.outputs["Color"], nodes["Background"].inputs["Color"])
    nodes["Background"].inputs["Strength"].default_value = 1.0

    verts, faces = read_obj(os.path.join(ASSETS, "models", s["model"]))
    world_verts, position = placed(s, verts)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([blender(v) for v in world_verts], [], faces)
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    obj = bpy.data.objects.new("model", mesh)
    scene.collection.objects.link(obj)
    mat = bpy.data.materials.new("diffuse")
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (0.8, 0.8, 0.8, 1.0)
    bsdf.inputs["Specular"].default_value = 0.0
    bsdf.inputs["Roughness"].default_value = 1.0
    mesh.materials.append(mat)

    bpy.ops.mesh.primitive_plane_add(size=40.0, location=(0.0, 0.0, 0.0))
    ground = bpy.context.active_object
    ground.is_shadow_catcher = True

    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(s["fov"])
    cam_data.clip_start = 0.01
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    eye, target = blender(s["camera"][0]), blender(s["camera"][1])
    cam.matrix_world = Matrix.Translation(eye) @ (target - eye).to_track_quat("-Z", "Z").to_matrix().to_4x4()
    scene.camera = cam

    bpy.context.view_layer.cycles.use_pass_shadow_catcher = True
    scene.use_nodes = True
    tree = scene.node_tree
    for n in list(tree.nodes):
        tree.nodes.remove(n)
    layers = tree.nodes.new("CompositorNodeRLayers")
    comp = tree.nodes.new("CompositorNodeComposite")
    comp.use_alpha = True
    tree.links.new(layers.outputs["Shadow Catcher"], comp.inputs["Image"])
    tree.links.new(layers.outputs["Alpha"], comp.inputs["Alpha"])

    d = os.path.join(out_dir, name)
    os.makedirs(d, exist_ok=True)
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.image_settings.color_depth = "16"
    scene.render.image_settings.exr_codec = "ZIP"
    scene.render.filepath = os.path.join(d, "reference.exr")
    bpy.ops.render.render(write_still=True)

    rel = os.path.relpath(ASSETS, d).replace(os.sep, "/")
    arl = {
        "environment": {"file": f"{rel}/hdri/{s['probe']}"},
        "model": {"file": f"{rel}/models/{s['model']}", "scale": s["size"], "rotation": s["turn"],
                  "position": [round(c, 6) for c in position]},
        "material": {"preset": "diffuse", "baseColor": [0.8, 0.8, 0.8]},
        "camera": {"position": list(s["camera"][0]), "target": list(s["camera"][1]), "fov": s["fov"]},
        "output": {"width": W, "height": H, "samples": 4},
        "ground": {"height": 0, "catcher": True, "size": 3.0},
        "post": {"enabled": False},
    }
    with open(os.path.join(d, "scene.json"), "w") as f:
        json.dump(arl, f, indent=1)
        f.write("\n")


args = sys.argv[sys.argv.index("--") + 1:]
out = os.path.abspath(args[0])
for n in (args[1:] or SCENES.keys()):
    build(n, SCENES[n], out)
