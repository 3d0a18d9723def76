#include "arlight/sh/Interchange.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "arlight/core/Error.h"
#include "arlight/io/JsonFile.h"

namespace arlight::sh {

namespace {
// ARCore's (Filament's) basis carries the Condon-Shortley phase on odd m.
constexpr float kSign[9] = {1, -1, 1, -1, 1, -1, 1, -1, 1};
}  // namespace

std::array<float, 27> toArcore(const ShCoeffs& L) {
    std::array<float, 27> out{};
    for (std::size_t k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c) out[3 * k + static_cast<std::size_t>(c)] = kSign[k] * L[k][c];
    return out;
}

ShCoeffs fromArcore(std::span<const float> a) {
    if (a.size() != 27)
        throw Error("ARCore spherical harmonics need 27 numbers (9 RGB coefficients), got " +
                    std::to_string(a.size()));
    ShCoeffs L{};
    for (std::size_t k = 0; k < 9; ++k)
        for (int c = 0; c < 3; ++c) {
            const float v = a[3 * k + static_cast<std::size_t>(c)];
            if (!std::isfinite(v))
                throw Error("ARCore spherical harmonics: number " +
                            std::to_string(3 * k + static_cast<std::size_t>(c)) + " is not finite");
            L[k][c] = kSign[k] * v;
        }
    return L;
}

ShCoeffs readArcoreFile(const std::filesystem::path& path) {
    const nlohmann::json j = io::readJsonFile(path);
    const nlohmann::json* array = &j;
    if (j.is_object()) {
        if (!j.contains("arcore"))
            fail(path.string(), "has no \"arcore\" key (27 numbers in ARCore's convention)");
        array = &j.at("arcore");
    }
    if (!array->is_array())
        fail(path.string(), "expected an array of 27 numbers (ARCore's spherical harmonics)");
    std::vector<float> values;
    for (const nlohmann::json& v : *array) {
        if (!v.is_number())
            fail(path.string(), "entry " + std::to_string(values.size()) + " is not a number");
        values.push_back(v.get<float>());
    }
    try {
        return fromArcore(values);
    } catch (const Error& e) {
        fail(path.string(), e.what());
    }
}

}  // namespace arlight::sh
