#pragma once
// JSON files of settings (scene files): each top-level key is a section bound to a declared schema
// (core/Settings.h). Unknown keys, values of the wrong type or out of range are errors naming the file and
// the key ("scene.json: key 'camera.fov' must be a number between 1 and 179"); relative paths are resolved
// against `base`.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "arlight/core/Settings.h"

namespace arlight::io {

/// Reads JSON text into the sections; returns the top-level keys it had. Throws Error naming `origin`.
std::set<std::string> readSettingsJson(const std::string& text, const std::string& origin,
                                       const std::filesystem::path& base,
                                       const std::vector<settings::Section>& sections);

}  // namespace arlight::io
