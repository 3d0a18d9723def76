#include "arlight/core/Settings.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace arlight::settings {

std::string formatNumber(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

namespace {

// A number from text, or nullopt.
std::optional<double> parseNumber(const std::string& text) {
    if (text.empty()) return std::nullopt;
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0' || !std::isfinite(d)) return std::nullopt;
    return d;
}

}  // namespace

Value fromText(const Field& f, const std::string& text) {
    switch (f.kind) {
        case Kind::Bool:
            if (text == "on" || text == "true") return true;
            if (text == "off" || text == "false") return false;
            throw Invalid("expected on or off, got '" + text + "'");
        case Kind::Int:
        case Kind::Number:
            if (const auto d = parseNumber(text)) return *d;
            throw Invalid("expected a number, got '" + text + "'");
        case Kind::AutoNumber:
            if (text == "auto") return text;
            if (const auto d = parseNumber(text)) return *d;
            return text;  // the field's own message names what it takes
        case Kind::Vec3:
        case Kind::Color: {
            std::vector<double> v;
            std::stringstream in(text);
            std::string part;
            while (std::getline(in, part, ',')) {
                const auto d = parseNumber(part);
                if (!d) throw Invalid("expected X,Y,Z, got '" + text + "'");
                v.push_back(*d);
            }
            if (v.size() != 3) throw Invalid("expected X,Y,Z, got '" + text + "'");
            return v;
        }
        case Kind::Custom:
            if (const auto d = parseNumber(text)) return *d;
            return text;
        case Kind::Choice:
        case Kind::Text:
        case Kind::Path:
            return text;
    }
    return text;
}

const Field* findField(const Bound& bound, const std::string& key, void** target) {
    const std::size_t dot = key.find('.');
    if (dot != std::string::npos) {
        for (const Child& c : bound.schema->children())
            if (c.name == key.substr(0, dot))
                return findField({c.schema, c.address(bound.self)}, key.substr(dot + 1), target);
    }
    for (const Field& f : bound.schema->fields())
        if (f.name == key) {
            *target = bound.self;
            return &f;
        }
    return nullptr;
}

namespace {
const Field* findControlIn(const Bound& b, const std::string& path, const std::string& name, void** target) {
    for (const Field& f : b.schema->fields())
        if ((!f.control.empty() && f.control == name) || path + f.name == name) {
            *target = b.self;
            return &f;
        }
    for (const Child& c : b.schema->children())
        if (const Field* f = findControlIn({c.schema, c.address(b.self)}, path + c.name + ".", name, target))
            return f;
    return nullptr;
}
}  // namespace

const Field* findControl(const std::vector<Section>& sections, const std::string& name, void** target) {
    for (const Section& s : sections)
        if (const Field* f = findControlIn(s.bound, s.name + ".", name, target)) return f;
    return nullptr;
}

const Field* SchemaBase::find(const std::string& name) const {
    for (const Field& f : mFields)
        if (f.name == name) return &f;
    return nullptr;
}

const Field& setFromText(const Bound& bound, const std::string& key, const std::string& text) {
    void* target = nullptr;
    const Field* f = findField(bound, key, &target);
    if (!f) throw Invalid("is not a setting");
    f->set(target, fromText(*f, text));
    return *f;
}

namespace {

void appendRows(std::string& out, const std::string& prefix, const SchemaBase& schema) {
    const std::vector<std::string> defaults = schema.defaults();
    std::size_t i = 0;
    for (const Field& f : schema.fields()) {
        std::string doc = f.doc;
        if (!f.units.empty()) doc += " (" + f.units + ")";
        if (f.kind == Kind::Int || f.kind == Kind::Number)
            doc += "; " + formatNumber(f.lo) + " to " + formatNumber(f.hi);
        if (!f.flag.empty()) doc += "; flag `" + f.flag + "`";
        std::string shown = defaults[i++];
        if (shown == "\"\"") shown = "none";
        out += "| `" + prefix + f.name + "` | " + f.type + " | " + shown + " | " + doc + " |\n";
    }
}

void appendChildren(std::string& out, const std::string& prefix, const SchemaBase& schema) {
    for (const Child& c : schema.children()) {
        appendRows(out, prefix + c.name + ".", *c.schema);
        appendChildren(out, prefix + c.name + ".", *c.schema);
    }
}

}  // namespace

std::string markdownReference(const std::vector<std::pair<std::string, const SchemaBase*>>& sections) {
    std::string out;
    for (const auto& [name, schema] : sections) {
        out += "### `" + name + "`\n\n" + schema->doc() +
               "\n\n| key | type | default | meaning |\n|---|---|---|---|\n";
        appendRows(out, name + ".", *schema);
        appendChildren(out, name + ".", *schema);
        if (!schema->example.empty()) out += "\n```json\n" + schema->example + "\n```\n";
        out += "\n";
    }
    return out;
}

}  // namespace arlight::settings
