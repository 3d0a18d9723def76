#include "arlight/io/JsonFile.h"

#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <sstream>
#include <string>

#include "arlight/core/Error.h"

namespace arlight::io {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) fail(path.string(), "cannot open");
    std::stringstream text;
    text << in.rdbuf();
    try {
        return nlohmann::json::parse(text.str());
    } catch (const nlohmann::json::exception& e) {
        // A syntax error, or a number that does not fit (1e999).
        const std::string m = e.what();
        fail(path.string(), "not valid JSON (" + m.substr(m.find(']') + 2) + ")");
    }
}

std::vector<glm::vec3> readDirectionList(const std::filesystem::path& path) {
    const nlohmann::json j = readJsonFile(path);
    if (!j.is_array()) fail(path.string(), "expected a JSON array of [x, y, z] directions");
    std::vector<glm::vec3> out;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const nlohmann::json& v = j[i];
        const std::string entry = "entry " + std::to_string(i);
        if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
            fail(path.string(), entry + " is not an [x, y, z] array of numbers");
        const glm::dvec3 d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
        const double len = glm::length(d);
        if (!(len > 0.0) || !std::isfinite(len))
            fail(path.string(), entry + " has no direction (zero or not finite)");
        out.emplace_back(d / len);
    }
    return out;
}

}  // namespace arlight::io
