// Renders a scene file with the library, on a headless OpenGL context, to an 8-bit sRGB PNG.
//   render_scene SCENE.json OUT.png [WIDTH HEIGHT]
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "arlight/gpu/Context.h"
#include "arlight/io/ImageIO.h"
#include "arlight/render/Renderer.h"
#include "arlight/render/Scene.h"
#include "arlight/render/SceneFile.h"

int main(int argc, char** argv) {
    if (argc != 3 && argc != 5) {
        std::fprintf(stderr, "usage: render_scene SCENE.json OUT.png [WIDTH HEIGHT]\n");
        return 2;
    }
    try {
        using namespace arlight;
        render::SceneDesc desc = render::readSceneFile(argv[1]);
        if (argc == 5) desc.output.width = std::atoi(argv[3]), desc.output.height = std::atoi(argv[4]);
        const render::Scene scene = render::loadScene(desc);
        auto context = gpu::HeadlessContext::create(false);
        render::Renderer renderer;
        render::applyScene(renderer, scene);
        renderer.render(scene.camera);
        io::writePngRgba8(argv[2], scene.width, scene.height, renderer.readDisplay(scene.exposure));
        std::printf("%s on %s\n", argv[2], context->renderer().c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_scene: %s\n", e.what());
        return 1;
    }
}
