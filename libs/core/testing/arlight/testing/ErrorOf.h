#pragma once
// What the tests of every module use to check an error's one-line message.
#include <functional>
#include <string>

#include "arlight/core/Error.h"

namespace arlight::test {

/// The message of the Error that `f` throws, or "" when it throws none.
inline std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace arlight::test
