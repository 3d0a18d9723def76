#pragma once
// Error: the one exception type arlight throws for bad input. Its message is a single line that names
// the file (or key) and the problem, ready to print as "arlight: <message>".

#include <stdexcept>
#include <string>
#include <string_view>

namespace arlight {

class Error : public std::runtime_error {
  public:
    /// An error with a complete one-line message.
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws Error("<path>: <problem>").
[[noreturn]] void fail(std::string_view path, std::string_view problem);

}  // namespace arlight
