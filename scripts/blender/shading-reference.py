# The object's own shading, path traced by Cycles: the reference arlight's diffuse lighting (SH irradiance,
# the extracted lights and their shadows, the AO and the interreflection) is held against
# (libs/render/tests/CyclesShadingTests.cpp, docs/interreflection.md).
#
#   blender -b --factory-startup -P scripts/blender/shading-reference.py -- OUT_DIR [SCENE ...]
#
# For each scene: OUT_DIR/NAME/scene.json (arlight's scene: the probe, the model placed with fit off, the
# camera, no ground, the post chain off) and OUT_DIR/NAME/reference.exr, 320 x 180, half float: the object's
# radiance (linear, the probe's units) and its coverage as alpha, over nothing. Cycles: 512 samples, 8
# bounces, no denoising, the film transparent; the object Lambertian (a Diffuse BSDF, roughness 0), albedo
# 0.8, so that it reflects onto itself as arlight's interreflection says; the probe the world at strength 1.
# These scenes are not the AR shadow scenes (shadow-reference.py): other probes, models and views.
import os
import sys

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from arlight_scene import ASSETS, add_camera, add_model, lambert, set_probe, start_scene, write_outputs  # noqa: E402

W, H = 320, 180

# name: probe, model, its largest side (m), turn about +Y (degrees), where it stands (x, z), the camera.
SCENES = {
    "sunrise-suzanne": dict(probe="sunrise.exr", model="suzanne.obj", size=0.35, turn=35, at=(0.0, 0.0),
                            camera=((0.45, 0.35, 0.75), (0.0, 0.14, 0.0)), fov=38),
    "apartment-bunny": dict(probe="apartment.exr", model="bunny.obj", size=0.4, turn=-25, at=(0.0, 0.0),
                            camera=((-0.5, 0.45, 0.8), (0.0, 0.13, 0.0)), fov=40),
    "city-suzanne": dict(probe="city.exr", model="suzanne.obj", size=0.35, turn=-40, at=(0.0, 0.0),
                         camera=((-0.3, 0.5, 0.8), (0.0, 0.13, 0.0)), fov=38),
    "studio-bunny": dict(probe="studio.exr", model="bunny.obj", size=0.4, turn=70, at=(0.0, 0.0),
                         camera=((0.7, 0.4, 0.5), (0.0, 0.13, 0.0)), fov=40),
    "sunset-suzanne": dict(probe="sunset.exr", model="suzanne.obj", size=0.35, turn=10, at=(0.0, 0.0),
                           camera=((0.2, 0.25, 0.85), (0.0, 0.15, 0.0)), fov=38),
}


def build(name, s, out_dir, samples):
    scene = start_scene(W, H, samples)
    set_probe(scene, os.path.join(ASSETS, "hdri", s["probe"]))
    mat = lambert("lambert", (0.8, 0.8, 0.8))
    position = add_model(scene, s, name, os.path.join(ASSETS, "models", s["model"]), mat)
    add_camera(scene, s)

    write_outputs(scene, out_dir, name, s, position, (W, H), {"enabled": False})


args = sys.argv[sys.argv.index("--") + 1:]
samples = int(os.environ.get("ARLIGHT_CYCLES_SAMPLES", "512"))
out = os.path.abspath(args[0])
for n in (args[1:] or SCENES.keys()):
    build(n, SCENES[n], out, samples)
