#include "arlight/core/AtomicFile.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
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

// The partial files, for the signal handler: fixed slots, claimed and released with atomics, so that the
// handler reads them without locks or allocation (unlink is async-signal-safe).
struct PartialSlot {
    std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
    char path[4096] = {};
};
std::array<PartialSlot, 64> gPartial;

extern "C" void removePartialFiles(int signal) {
    for (PartialSlot& slot : gPartial)
        if (slot.state.load() == 2) ::unlink(slot.path);
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

}  // namespace

PartialFile::PartialFile(const fs::path& path) {
    const std::string text = fs::absolute(path).string();
    if (text.size() >= sizeof(PartialSlot::path)) return;
    for (int i = 0; i < static_cast<int>(gPartial.size()); ++i) {
        int expected = 0;
        if (gPartial[i].state.compare_exchange_strong(expected, 1)) {
            std::memcpy(gPartial[i].path, text.c_str(), text.size() + 1);
            gPartial[i].state.store(2);
            mSlot = i;
            return;
        }
    }
}

PartialFile::~PartialFile() {
    if (mSlot >= 0) gPartial[static_cast<std::size_t>(mSlot)].state.store(0);
}

void installInterruptCleanup() {
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, removePartialFiles);
}

void refuseInputAsOutput(const fs::path& output, std::span<const fs::path> inputs) {
    if (output.empty()) return;
    std::error_code ec;
    const fs::path out = fs::weakly_canonical(output, ec);
    for (const fs::path& in : inputs) {
        if (in.empty()) continue;
        std::error_code e1, e2;
        const bool same = fs::exists(output, e1) && fs::exists(in, e2) ? fs::equivalent(output, in, ec)
                                                                       : out == fs::weakly_canonical(in, e1);
        if (same) fail(output.string(), "is also an input; write the result elsewhere");
    }
}

std::vector<unsigned char> readFileBytes(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(path.string() + ": no such file");
    if (fs::is_directory(path, ec)) throw Error(path.string() + ": is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path.string() + ": cannot open for reading");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty()) throw Error(path.string() + ": empty file");
    return bytes;
}

void writeFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& writer) {
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(parent, ec))
        fail(path.string(), "cannot write: folder '" + parent.string() + "' does not exist");
    if (fs::is_directory(path, ec)) fail(path.string(), "cannot write: it is a folder");
    const fs::path tmp = temporaryBeside(path);
    const PartialFile partial(tmp);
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
