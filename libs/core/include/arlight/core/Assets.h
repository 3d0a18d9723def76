#pragma once
// Where the shipped assets (demo scenes, probes, meshes, plates) are at run time: the folder named by the
// environment variable ARLIGHT_ASSET_DIR, else the one beside the running program - <prefix>/share/arlight
// for an installed bin/arlight, or, for a program in a build tree, the assets/ of the source tree
// above it. No
// path is compiled in, so an installed or moved tree finds its own.

#include <filesystem>

namespace arlight {

/// The asset folder (holding scenes/); throws Error naming the places tried when there is none.
std::filesystem::path assetDirectory();

}  // namespace arlight
