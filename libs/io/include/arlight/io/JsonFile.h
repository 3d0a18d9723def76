#pragma once
// JSON files read whole, with the one-line errors every reader of arlight gives ("<path>: cannot open",
// "<path>: not valid JSON ...").

#include <filesystem>
#include <nlohmann/json.hpp>

namespace arlight::io {

/// Parses a JSON file; throws Error naming the file when it cannot be opened or is not valid JSON.
nlohmann::json readJsonFile(const std::filesystem::path& path);

}  // namespace arlight::io
