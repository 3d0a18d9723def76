#pragma once
// What every arlight libFuzzer target shares. The loaders read paths, as the command line does, so the input
// is written to a file in a folder of this process's own. The rule a target checks: a loader returns, or
// throws arlight::Error (the one-line message the command line prints). Anything else is a finding: a
// crash, a sanitizer report, another exception type (the command line's "internal error"), a run past
// libFuzzer's -timeout, or memory past its -rss_limit_mb / -malloc_limit_mb.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "arlight/core/Error.h"
#include "arlight/core/Log.h"

namespace arlight::fuzz {

/// This process's folder for input files, removed at exit.
inline const std::filesystem::path& workFolder() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path d =
            std::filesystem::temp_directory_path() / ("arlight-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(workFolder(), ec);
        });
        return d;
    }();
    return dir;
}

/// Writes `bytes` to the file `name` in the work folder and returns its path.
inline std::filesystem::path writeInput(const std::string& name, std::string_view bytes) {
    const std::filesystem::path p = workFolder() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p;
}

/// The input as text.
inline std::string_view text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Quiet logs and a small pixel budget, so that a legal but large image is refused rather than taking the
/// run past its memory limit (the budget itself is tested in io_tests).
inline void initialise() {
    log::setLevel(log::Level::Error);
    ::setenv("ARLIGHT_MAX_PIXELS", "1048576", 1);
}

/// Runs a loader on one input: returning or throwing Error is fine, anything else propagates.
template <class F>
int run(F&& load) {
    try {
        load();
    } catch (const Error&) {
    }
    return 0;
}

}  // namespace arlight::fuzz

/// Each target's setup (libFuzzer calls it once).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
    arlight::fuzz::initialise();
    return 0;
}
