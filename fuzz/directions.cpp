// Fuzz target: readDirectionList (the normals of `arlight probe irradiance`, JSON).
#include "FuzzInput.h"
#include "arlight/io/JsonFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("normals.json", fuzz::text(data, size));
    return fuzz::run([&] { io::readDirectionList(path); });
}
