#include "arlight/core/AtomicFile.h"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <string>
#include <system_error>

#include "arlight/core/Error.h"

namespace arlight {
namespace fs = std::filesystem;

namespace {

fs::path temporaryBeside(const fs::path& path) {
    static std::atomic<int> counter{0};
    fs::path tmp = path;
    tmp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    // Keep the real extension last: some writers (OpenEXR, stb) do not care, but tools looking at
    // the temporary file might.
    tmp += path.extension();
    return tmp;
}

}  // namespace

void writeFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& writer) {
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(parent, ec))
        fail(path.string(), "cannot write: folder '" + parent.string() + "' does not exist");
    if (fs::is_directory(path, ec)) fail(path.string(), "cannot write: it is a folder");
    const fs::path tmp = temporaryBeside(path);
    try {
        writer(tmp);
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        const std::string why = ec.message();  // (remove() below would overwrite ec)
        std::error_code ignored;
        fs::remove(tmp, ignored);
        fail(path.string(), "cannot write: " + why);
    }
}

void writeFileAtomically(const fs::path& path, std::span<const unsigned char> bytes) {
    writeFileAtomically(path, [&](const fs::path& tmp) {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) fail(path.string(), "cannot open for writing");
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
        out.close();
        if (!out) fail(path.string(), "write failed (disk full?)");
    });
}

}  // namespace arlight
