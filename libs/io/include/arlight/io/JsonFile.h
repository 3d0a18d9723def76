#pragma once
// JSON files read whole, with the one-line errors every reader of arlight gives ("<path>: cannot open",
// "<path>: not valid JSON ...").

#include <filesystem>
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>
#include <vector>

namespace arlight::io {

/// Parses a JSON file; throws Error naming the file when it cannot be opened or is not valid JSON.
nlohmann::json readJsonFile(const std::filesystem::path& path);

/// Reads a JSON list of directions, [[x, y, z], ...], each normalised; throws Error naming the file and the
/// entry that is not three finite numbers with a length.
std::vector<glm::vec3> readDirectionList(const std::filesystem::path& path);

}  // namespace arlight::io
