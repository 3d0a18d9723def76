#include "arlight/io/SettingsFile.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "arlight/core/Error.h"

namespace arlight::io {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A JSON value as a settings value (anything else becomes a value no field takes).
settings::Value toValue(const json& v) {
    if (v.is_boolean()) return v.get<bool>();
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) return v.get<std::string>();
    if (v.is_array()) {
        std::vector<double> out;
        for (const json& e : v) {
            if (!e.is_number()) return std::vector<double>{};
            out.push_back(e.get<double>());
        }
        return out;
    }
    return std::vector<double>{};
}

class Reader {
  public:
    Reader(std::string origin, fs::path base) : mOrigin(std::move(origin)), mBase(std::move(base)) {}

    void section(const json& obj, const std::string& prefix, const settings::Bound& b) const {
        if (!obj.is_object()) fail(mOrigin, "key '" + prefix + "' must be an object");
        const settings::SchemaBase& schema = *b.schema;
        for (auto it = obj.begin(); it != obj.end(); ++it) {
            bool known = schema.find(it.key()) != nullptr;
            for (const settings::Child& c : schema.children()) known = known || c.name == it.key();
            if (!known) fail(mOrigin, "unknown key '" + prefix + "." + it.key() + "'");
        }
        schema.present(b.self);
        for (const settings::Field& f : schema.fields()) {
            if (!obj.contains(f.name)) continue;
            settings::Value v = toValue(obj.at(f.name));
            if (f.kind == settings::Kind::Path)
                if (const std::string* s = std::get_if<std::string>(&v);
                    s && !s->empty() && fs::path(*s).is_relative())
                    v = (mBase / *s).string();
            try {
                f.set(b.self, v);
            } catch (const settings::Invalid& e) {
                fail(mOrigin, "key '" + prefix + "." + f.name + "' " + e.what());
            }
        }
        for (const settings::Child& c : schema.children())
            if (obj.contains(c.name))
                section(obj.at(c.name), prefix + "." + c.name, {c.schema, c.address(b.self)});
        try {
            schema.validate(b.self);
        } catch (const settings::Invalid& e) {
            fail(mOrigin, e.what());
        }
    }

  private:
    std::string mOrigin;
    fs::path mBase;
};

}  // namespace

std::set<std::string> readSettingsJson(const std::string& text, const std::string& origin,
                                       const fs::path& base, const std::vector<settings::Section>& sections) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::parse_error& e) {
        const std::string m = e.what();
        fail(origin, "not valid JSON: " + m.substr(m.find(']') + 2));
    } catch (const json::exception& e) {
        const std::string m = e.what();
        fail(origin, "not valid JSON: " + m.substr(m.find(']') + 2));
    }
    if (!j.is_object()) fail(origin, "key '(top level)' must be an object");
    std::set<std::string> present;
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const settings::Section& s : sections) known = known || s.name == it.key();
        if (!known) fail(origin, "unknown key '" + it.key() + "'");
        present.insert(it.key());
    }
    const Reader r(origin, base);
    for (const settings::Section& s : sections)
        if (j.contains(s.name)) r.section(j.at(s.name), s.name, s.bound);
    return present;
}

}  // namespace arlight::io
