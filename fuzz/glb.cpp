// Fuzz target: readMesh on a binary glTF (.glb).
#include "FuzzInput.h"
#include "arlight/io/MeshIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("model.glb", fuzz::text(data, size));
    return fuzz::run([&] { io::readMesh(path); });
}
