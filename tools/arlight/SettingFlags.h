#pragma once
// Command-line flags bound to declared settings (core/Settings.h): every field with a flag name becomes an
// option whose help is the field's doc, type and default; the values are kept as text and applied after
// the scene file is read (flags override it), each error naming its flag ("--bloom: must be one of off,
// paper, modern (got 'x')").

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "arlight/core/Settings.h"

namespace arlight::tool {

class SettingFlags {
  public:
    /// Adds the flags of `sections` (bound to objects holding the defaults shown in the help) to `cmd`,
    /// but those in `skip`.
    void add(CLI::App* cmd, const std::vector<settings::Section>& sections,
             const std::set<std::string>& skip = {});
    /// Sets every flag given on the command line in the same sections bound to another object; throws
    /// Error naming the flag.
    void apply(const std::vector<settings::Section>& sections) const;
    /// Whether the flag was given.
    bool given(const std::string& flag) const { return mValues->count(flag) > 0; }
    /// The flag's text (empty when not given).
    std::string value(const std::string& flag) const {
        const auto it = mValues->find(flag);
        return it == mValues->end() ? std::string() : it->second;
    }

  private:
    struct Binding {
        std::string flag, section, key;
    };
    std::vector<Binding> mBindings;
    std::shared_ptr<std::map<std::string, std::string>> mValues =
        std::make_shared<std::map<std::string, std::string>>();
};

}  // namespace arlight::tool
