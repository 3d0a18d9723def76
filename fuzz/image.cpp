// Fuzz target: readImage on any bytes (OpenEXR, Radiance HDR, PNG, JPEG, chosen by the content).
#include "FuzzInput.h"
#include "arlight/io/ImageIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("input", fuzz::text(data, size));
    return fuzz::run([&] { io::readImage(path); });
}
