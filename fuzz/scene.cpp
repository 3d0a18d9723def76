// Fuzz target: the scene-file parser (JSON checked against every declared setting).
#include "FuzzInput.h"
#include "arlight/render/SceneFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const std::string in(fuzz::text(data, size));
    return fuzz::run([&] { render::parseScene(in, "scene.json", fuzz::workFolder()); });
}
