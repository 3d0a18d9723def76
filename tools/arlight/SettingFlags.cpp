#include "SettingFlags.h"

#include "arlight/core/Error.h"

namespace arlight::tool {

namespace {

// Calls fn(field, object, key path) for every field below a bound schema.
template <class Fn>
void visit(const settings::Bound& b, const std::string& prefix, Fn&& fn) {
    for (const settings::Field& f : b.schema->fields()) fn(f, b.self, prefix + f.name);
    for (const settings::Child& c : b.schema->children())
        visit({c.schema, c.address(b.self)}, prefix + c.name + ".", fn);
}

}  // namespace

void SettingFlags::add(CLI::App* cmd, const std::vector<settings::Section>& sections,
                       const std::set<std::string>& skip) {
    for (const settings::Section& s : sections)
        visit(s.bound, "", [&](const settings::Field& f, const void* self, const std::string& key) {
            if (f.flag.empty() || skip.count(f.flag)) return;
            std::string help = f.doc;
            if (!f.units.empty()) help += " (" + f.units + ")";
            if (f.kind == settings::Kind::Choice) {
                std::string names;
                for (const std::string& c : f.choices) names += (names.empty() ? "" : ", ") + c;
                help += ": " + names;
            } else if (f.kind == settings::Kind::Bool) {
                help += ": on or off";
            }
            help += " [scene " + s.name + "." + key + ", default " + f.show(self) + "]";
            auto values = mValues;
            const std::string flag = f.flag;
            cmd->add_option_function<std::string>(
                flag, [values, flag](const std::string& v) { (*values)[flag] = v; }, help);
            mBindings.push_back({flag, s.name, key});
        });
}

void SettingFlags::apply(const std::vector<settings::Section>& sections) const {
    for (const Binding& b : mBindings) {
        const auto it = mValues->find(b.flag);
        if (it == mValues->end()) continue;
        for (const settings::Section& s : sections) {
            if (s.name != b.section) continue;
            try {
                settings::setFromText(s.bound, b.key, it->second);
            } catch (const settings::Invalid& e) {
                fail(b.flag, e.what());
            }
        }
    }
}

}  // namespace arlight::tool
