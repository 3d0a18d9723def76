# Contact shadows on a shadow-catching ground, path traced by Cycles: the reference arlight's AR shadow is held
# against (libs/render/tests/CyclesShadowTests.cpp, docs/ar.md#contact-shadows-against-a-path-tracer).
#
#   blender -b --factory-startup -P scripts/blender/shadow-reference.py -- OUT_DIR [SCENE ...]
#
# For each scene: OUT_DIR/NAME/scene.json (arlight's scene: the probe, the model placed with fit off, the
# camera, a catcher ground) and OUT_DIR/NAME/reference.exr, 320 x 180, half float, whose RGB is Cycles' shadow
# catcher pass (what multiplies the plate: 1 where the object takes no light from the ground) and whose alpha is
# the object's coverage, and OUT_DIR/NAME/object.exr, the object's radiance over nothing (the combined pass:
# lit by the probe and by the ground under it, shadowed by the object, as arlight's object in AR is). Cycles:
# 512 samples, 8 bounces, no denoising, the film transparent; the object Lambertian, albedo 0.8; the ground
# Lambertian with the real ground's albedo as the probe shows it (arlight_scene.ground_albedo: a catcher
# still lights the objects by its material); the probe the world at strength 1 (arlight's lat-long: the image centre faces +X,
# +Y up; Blender is +Z up, arlight (x, y, z) is Blender (x, -z, y), and Cycles' lat-long then agrees).
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from arlight_scene import (  # noqa: E402
    ASSETS, add_camera, add_model, ground_albedo, lambert, set_probe, start_scene, write_outputs)  # noqa: E402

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


def build(name, s, out_dir):
    scene = start_scene(W, H, 512)
    probe = os.path.join(ASSETS, "hdri", s["probe"])
    set_probe(scene, probe)
    position = add_model(scene, s, name, os.path.join(ASSETS, "models", s["model"]), lambert("object", (0.8,) * 3))

    bpy.ops.mesh.primitive_plane_add(size=40.0, location=(0.0, 0.0, 0.0))
    ground = bpy.context.active_object
    ground.is_shadow_catcher = True
    albedo = ground_albedo(probe)
    print(f"{name}: the ground's albedo {albedo[0]:.3f} {albedo[1]:.3f} {albedo[2]:.3f}")
    ground.data.materials.append(lambert("ground", albedo))

    add_camera(scene, s)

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
    # The object's own radiance beside it (the file output node names it object0001.exr).
    d = os.path.join(out_dir, name)
    os.makedirs(d, exist_ok=True)
    out = tree.nodes.new("CompositorNodeOutputFile")
    out.base_path = d
    out.file_slots[0].path = "object"
    out.format.file_format = "OPEN_EXR"
    out.format.color_mode = "RGBA"
    out.format.color_depth = "16"
    out.format.exr_codec = "ZIP"
    tree.links.new(layers.outputs["Image"], out.inputs[0])

    write_outputs(scene, out_dir, name, s, position, (W, H), {"height": 0, "catcher": True, "size": 3.0})
    os.replace(os.path.join(d, f"object{scene.frame_current:04d}.exr"), os.path.join(d, "object.exr"))


args = sys.argv[sys.argv.index("--") + 1:]
out = os.path.abspath(args[0])
for n in (args[1:] or SCENES.keys()):
    build(n, SCENES[n], out)
