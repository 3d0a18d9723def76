// Fuzz target: readArcoreFile (27 spherical-harmonic numbers in ARCore's convention, JSON).
#include "FuzzInput.h"
#include "arlight/sh/Interchange.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("sh.json", fuzz::text(data, size));
    return fuzz::run([&] { sh::readArcoreFile(path); });
}
