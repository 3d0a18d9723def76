#include "arlight/io/JsonFile.h"

#include <fstream>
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

}  // namespace arlight::io
