#pragma once
// Whole files: read in one piece (readFileBytes), and written atomically (writeFileAtomically): output
// files appear complete or not at all (written beside the target under a
// temporary name, then renamed), so a failed or interrupted write never leaves a half-written file.

#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace arlight {

/// A whole file's bytes; throws Error naming the path when it is missing, a folder, unreadable or empty.
std::vector<unsigned char> readFileBytes(const std::filesystem::path& path);

/// Writes bytes to path atomically; throws Error naming the path on failure.
void writeFileAtomically(const std::filesystem::path& path, std::span<const unsigned char> bytes);

/// Calls writer(tempPath) to produce the file under a temporary name, then renames it to path.
/// If writer throws, the temporary file is removed and the exception propagates; path is untouched.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& writer);

/// Marks a file being written under a temporary name for the life of this object: if SIGINT, SIGTERM or
/// SIGHUP stops the process meanwhile, the file is removed (with installInterruptCleanup). At most 64 at
/// once.
class PartialFile {
  public:
    explicit PartialFile(const std::filesystem::path& path);
    ~PartialFile();
    PartialFile(const PartialFile&) = delete;
    PartialFile& operator=(const PartialFile&) = delete;

  private:
    int mSlot = -1;
};

/// Installs the handlers of SIGINT, SIGTERM and SIGHUP that remove every PartialFile, then end the process
/// by the same signal (exit status 128 + its number). For programs; a library leaves signals alone.
void installInterruptCleanup();

/// Throws Error("<output>: is also an input; write the result elsewhere") when `output` names the same file
/// as one of `inputs` (by identity when both exist, else by normalised path), so that a command cannot
/// destroy what it reads. Empty paths are skipped.
void refuseInputAsOutput(const std::filesystem::path& output, std::span<const std::filesystem::path> inputs);

}  // namespace arlight
