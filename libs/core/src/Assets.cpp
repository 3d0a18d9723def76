#include "arlight/core/Assets.h"

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

#include "arlight/core/Error.h"

namespace arlight {
namespace fs = std::filesystem;

std::filesystem::path assetDirectory() {
    std::vector<fs::path> tried;
    auto holdsAssets = [&](const fs::path& dir) {
        std::error_code ec;
        tried.push_back(dir);
        return fs::is_directory(dir / "scenes", ec);
    };
    if (const char* env = std::getenv("ARLIGHT_ASSET_DIR"); env && *env) {
        if (holdsAssets(env)) return fs::path(env);
        throw Error(std::string(env) + ": ARLIGHT_ASSET_DIR names no asset folder (it has no scenes/)");
    }
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        // Installed: <prefix>/bin/arlight and <prefix>/share/arlight. In a build tree: the source tree's
        // assets/ a few folders up (build/<preset>/tools/arlight/arlight).
        const fs::path bin = exe.parent_path();
        if (holdsAssets(bin.parent_path() / "share" / "arlight"))
            return fs::weakly_canonical(bin.parent_path() / "share" / "arlight", ec);
        fs::path dir = bin;
        for (int up = 0; up < 6 && dir.has_parent_path() && dir != dir.root_path();
             ++up, dir = dir.parent_path())
            if (fs::exists(dir / "CMakeLists.txt", ec) && holdsAssets(dir / "assets")) return dir / "assets";
    }
    std::string places;
    for (const fs::path& p : tried) places += (places.empty() ? "" : ", ") + p.string();
    throw Error("cannot find the shipped assets (tried " +
                (places.empty() ? std::string("nothing") : places) +
                "); set ARLIGHT_ASSET_DIR to the folder holding scenes/");
}

}  // namespace arlight
