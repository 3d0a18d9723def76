// Fuzz target: readMesh on an OBJ and its material library. The input is the OBJ, then a line "#--mtl--",
// then model.mtl (which the OBJ names with "mtllib model.mtl").
#include "FuzzInput.h"
#include "arlight/io/MeshIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const std::string_view in = fuzz::text(data, size);
    constexpr std::string_view marker = "#--mtl--\n";
    const std::size_t split = in.find(marker);
    const auto path = fuzz::writeInput("model.obj", in.substr(0, split));
    fuzz::writeInput("model.mtl", split == std::string_view::npos ? "" : in.substr(split + marker.size()));
    return fuzz::run([&] { io::readMesh(path); });
}
