// Fuzz target: readCalibration (OpenCV's YAML or XML calibration format, read by yaml-cpp or tinyxml2 as the
// content says).
#include "arlight/capture/Calibration.h"

#include "FuzzInput.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace arlight;
    const auto path = fuzz::writeInput("camera.yml", fuzz::text(data, size));
    return fuzz::run([&] { capture::readCalibration(path); });
}
