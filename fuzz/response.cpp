// Fuzz target: loadResponse (a camera response curve, JSON).
#include "FuzzInput.h"
#include "arlight/capture/Brackets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("response.json", fuzz::text(data, size));
    return fuzz::run([&] { capture::loadResponse(path); });
}
