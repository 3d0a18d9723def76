// Fuzz target: readMesh on a .gltf (JSON, buffers as data URIs or the file model.bin). The input is the
// JSON, then optionally a line "#--bin--" and the bytes of model.bin.
#include "FuzzInput.h"
#include "arlight/io/MeshIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const std::string_view in = fuzz::text(data, size);
    constexpr std::string_view marker = "\n#--bin--\n";
    const std::size_t split = in.find(marker);
    const auto path = fuzz::writeInput("model.gltf", in.substr(0, split));
    fuzz::writeInput("model.bin", split == std::string_view::npos ? "" : in.substr(split + marker.size()));
    return fuzz::run([&] { io::readMesh(path); });
}
