# What the Cycles reference scripts share: the shipped OBJ read as arlight reads it, the model placed as
# arlight's scene file places it (fit on, standing on y = 0), and arlight's +Y-up axes in Blender's +Z-up ones
# (arlight (x, y, z) is Blender (x, -z, y)).
import json
import math
import os

import bpy
from mathutils import Matrix, Vector

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
ASSETS = os.path.join(ROOT, "assets")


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


def start_scene(width, height, samples):
    """An empty scene for Cycles on the CPU: `samples` a pixel, 8 bounces, no denoising, seed 1, the film
    transparent, the Standard view transform (linear output)."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 8
    scene.cycles.seed = 1
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.film_transparent = True
    scene.view_settings.view_transform = "Standard"
    return scene


def set_probe(scene, path):
    """The probe as the world at strength 1. Cycles' lat-long: u = 0.5 - atan2(y, x) / (2 pi) of the Blender
    direction (x, y, z) = arlight's (x, -z, y), so u = 0.5 + atan2(z, x) / (2 pi) in arlight's terms:
    arlight's convention as it is."""
    world = bpy.data.worlds.new("probe")
    scene.world = world
    world.use_nodes = True
    nodes, links = world.node_tree.nodes, world.node_tree.links
    env = nodes.new("ShaderNodeTexEnvironment")
    env.image = bpy.data.images.load(path)
    links.new(env.outputs["Color"], nodes["Background"].inputs["Color"])
    nodes["Background"].inputs["Strength"].default_value = 1.0


def lambert(name, rgb):
    """A Lambertian material (a Diffuse BSDF, roughness 0) of albedo `rgb`: what arlight's interreflection
    and ground bounce assume."""
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    for n in list(nodes):
        nodes.remove(n)
    bsdf = nodes.new("ShaderNodeBsdfDiffuse")
    bsdf.inputs["Color"].default_value = (rgb[0], rgb[1], rgb[2], 1.0)
    bsdf.inputs["Roughness"].default_value = 0.0
    out = nodes.new("ShaderNodeOutputMaterial")
    mat.node_tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    return mat


def ground_albedo(path):
    """The real ground's albedo as the probe shows it, per channel: the irradiance a downward normal takes
    from the lower hemisphere over the irradiance an upward one takes from the upper (cosine integrals over
    the lat-long's texels), what a Lambertian ground lit by the sky must reflect to look as it does in the
    probe; clamped to [0, 1]."""
    import numpy as np

    img = bpy.data.images.load(path)
    w, h = img.size
    px = np.empty(w * h * 4, dtype=np.float32)
    img.pixels.foreach_get(px)
    rgb = px.reshape(h, w, 4)[:, :, :3].astype(np.float64)
    # Blender's rows run from the bottom (straight down) to the top (straight up).
    elevation = (np.arange(h) + 0.5) / h * np.pi - 0.5 * np.pi
    weight = np.abs(np.sin(elevation)) * np.cos(elevation)  # cosine to the vertical times the texel's area
    per_row = rgb.sum(axis=1) * weight[:, None]
    up = per_row[elevation > 0].sum(axis=0)
    down = per_row[elevation < 0].sum(axis=0)
    return tuple(float(min(1.0, max(0.0, d / u))) if u > 0 else 0.0 for d, u in zip(down, up))


def add_model(scene, s, name, model_path, material):
    """The model placed as arlight places it (smooth shaded) with `material`; returns its position."""
    verts, faces = read_obj(model_path)
    world_verts, position = placed(s, verts)
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([blender(v) for v in world_verts], [], faces)
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    obj = bpy.data.objects.new("model", mesh)
    scene.collection.objects.link(obj)
    mesh.materials.append(material)
    return position


def add_camera(scene, s):
    """The camera at s["camera"] = (eye, target), s["fov"] degrees vertical."""
    cam_data = bpy.data.cameras.new("camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(s["fov"])
    cam_data.clip_start = 0.01
    cam = bpy.data.objects.new("camera", cam_data)
    scene.collection.objects.link(cam)
    eye, target = blender(s["camera"][0]), blender(s["camera"][1])
    cam.matrix_world = Matrix.Translation(eye) @ (target - eye).to_track_quat("-Z", "Y").to_matrix().to_4x4()
    scene.camera = cam


def render_exr(scene, path):
    """Renders the scene to `path`: RGBA, half float, ZIP."""
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_mode = "RGBA"
    scene.render.image_settings.color_depth = "16"
    scene.render.image_settings.exr_codec = "ZIP"
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def write_outputs(scene, out_dir, name, s, position, size, ground):
    """Renders OUT_DIR/NAME/reference.exr and writes beside it arlight's scene.json: the probe, the model
    placed with fit off at `position`, a diffuse 0.8 material, the camera, `size` (w, h) at 4 samples,
    `ground` (its scene key), the post chain off."""
    d = os.path.join(out_dir, name)
    os.makedirs(d, exist_ok=True)
    render_exr(scene, os.path.join(d, "reference.exr"))
    rel = os.path.relpath(ASSETS, d).replace(os.sep, "/")
    arl = {
        "environment": {"file": f"{rel}/hdri/{s['probe']}"},
        "model": {"file": f"{rel}/models/{s['model']}", "scale": s["size"], "rotation": s["turn"],
                  "position": [round(c, 6) for c in position]},
        "material": {"preset": "diffuse", "baseColor": [0.8, 0.8, 0.8]},
        "camera": {"position": list(s["camera"][0]), "target": list(s["camera"][1]), "fov": s["fov"]},
        "output": {"width": size[0], "height": size[1], "samples": 4},
        "ground": ground,
        "post": {"enabled": False},
    }
    with open(os.path.join(d, "scene.json"), "w") as f:
        json.dump(arl, f, indent=1)
        f.write("\n")
