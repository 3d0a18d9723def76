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
        const fs::path bin = exe.parent_path();
        for (const fs::path& dir : {bin / ".." / "share" / "arlight", bin / ".." / ".." / ".." / "assets"})
            if (holdsAssets(dir)) return fs::weakly_canonical(dir, ec);
    }
    std::string places;
    for (const fs::path& p : tried) places += (places.empty() ? "" : ", ") + p.string();
    throw Error("cannot find the shipped assets (tried " +
                (places.empty() ? std::string("nothing") : places) +
                "); set ARLIGHT_ASSET_DIR to the folder holding scenes/");
}

}  // namespace arlight
