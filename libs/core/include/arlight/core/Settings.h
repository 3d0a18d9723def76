#pragma once
// Settings declared once (after pbrt-v4's ParameterDictionary): each module declares the settings of the
// struct it owns - name, type, default, range or enum names, units, a one-line doc, and optionally its
// command-line flag and viewer control - in a Schema<T> next to that struct. Every consumer binds to the
// declarations: the scene-file parser (render/SceneFile.h), the `render` and `tonemap` flags
// (tools/arlight/SettingFlags.h), the viewer's `--set` and its panel, and the reference in
// docs/scene-format.md (`arlight settings --markdown`). Adding a numeric setting to an effect is one
// declaration plus its use.
//
// Values arrive either typed (a scene file's JSON: a bool, a number, a string, an array of numbers) or as
// text (a flag, `--set`). A field checks its value and throws Invalid with the end of a sentence ("must be
// between 1 and 3", "must be one of off, paper, modern (got 'x')"), which the consumer prefixes with where
// the value came from ("scene.json: key 'ao.passes' ", "--ao-passes: ").

#include <cmath>
#include <deque>
#include <functional>
#include <glm/vec3.hpp>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "arlight/core/Error.h"

namespace arlight::settings {

/// A value as a scene file or a command line gives it.
using Value = std::variant<bool, double, std::string, std::vector<double>>;

/// A value a field does not take; what() ends a sentence that names the source ("must be ...").
class Invalid : public std::runtime_error {
  public:
    explicit Invalid(const std::string& what) : std::runtime_error(what) {}
};

/// Three numbers as floats; throws Invalid unless `v` is an array of three that a float can hold (a cast
/// of 1e300 to float is undefined behaviour).
inline glm::vec3 vec3Of(const Value& v) {
    const auto* a = std::get_if<std::vector<double>>(&v);
    if (!a || a->size() != 3) throw Invalid("must be an array of 3 numbers");
    for (const double x : *a)
        if (!(std::abs(x) <= static_cast<double>(std::numeric_limits<float>::max())))
            throw Invalid("must be an array of 3 finite numbers within +-3.4e38");
    return {static_cast<float>((*a)[0]), static_cast<float>((*a)[1]), static_cast<float>((*a)[2])};
}

/// What a field holds, for text parsing, the panel's widget and the docs.
enum class Kind { Bool, Int, Number, Choice, Text, Path, Vec3, Color, AutoNumber, Custom };

/// Formats a number the way messages and docs print it (shortest form: 0.18, 1e+06).
std::string formatNumber(double v);

/// One declared setting. Access to the object goes through `self`, the address of the struct the
/// schema describes.
struct Field {
    std::string name;  ///< key within its section ("passes")
    Kind kind = Kind::Text;
    std::string doc;            ///< one line
    std::string units;          ///< "s", "m", "deg", "EV" ("" if none)
    double lo = 0, hi = 0;      ///< Int, Number, AutoNumber: the accepted range
    double uiLo = 0, uiHi = 0;  ///< the panel's slider range (the accepted range if not set)
    bool uiLog = false;         ///< the panel's slider is logarithmic
    double uiAuto = 0;          ///< AutoNumber: the value the panel starts from when "auto"
    std::vector<std::string>
        choices;          ///< Choice: the names, in order; Custom: names the panel offers (optional)
    std::string flag;     ///< command-line flag ("--ao-passes"; "" = none)
    std::string control;  ///< viewer `--set` name ("" = the section's key path)
    std::string type;     ///< the docs' type column
    std::function<void(void* self, const Value& v)> assign;  ///< throws Invalid
    std::function<std::string(const void* self)> show;       ///< the current value as text
    std::function<void*(void* self)> address;  ///< the member (Bool: bool, Int: int, Number: float...)
    std::function<void(void* self)> afterSet;  ///< runs after any change (the panel writes through address)

    /// Assigns a value (throws Invalid), then runs afterSet.
    void set(void* self, const Value& v) const {
        assign(self, v);
        if (afterSet) afterSet(self);
    }
};

/// Parses text (a flag or `--set` value) into the Value a field of this kind takes; throws Invalid
/// ("expected on or off, got 'x'").
Value fromText(const Field& field, const std::string& text);

class SchemaBase;

/// A nested object ("post.adaptation"): its key, how to reach it, and its schema.
struct Child {
    std::string name;
    std::function<void*(void*)> address;
    const SchemaBase* schema = nullptr;
};

/// The fields of one struct, type-erased (Schema<T> declares them).
class SchemaBase {
  public:
    virtual ~SchemaBase() = default;
    /// The section's doc.
    const std::string& doc() const { return mDoc; }
    /// An example of the section in a scene file, for the docs ("" if none).
    std::string example;
    /// The fields, in declaration order (the order values are applied in).
    const std::deque<Field>& fields() const { return mFields; }
    /// The nested objects.
    const std::vector<Child>& children() const { return mChildren; }
    /// The field named `name`, or null.
    const Field* find(const std::string& name) const;
    /// Runs when the section appears in a scene file, before its keys (a ground that is present is on).
    void present(void* self) const {
        if (mOnPresent) mOnPresent(self);
    }
    /// Checks the section as a whole after its keys; throws Invalid naming the key ("key 'x' ...").
    void validate(void* self) const {
        if (mValidate) mValidate(self);
    }
    /// The defaults as text, per field (from a default-constructed object).
    virtual std::vector<std::string> defaults() const = 0;

  protected:
    explicit SchemaBase(std::string doc) : mDoc(std::move(doc)) {}
    std::string mDoc;
    std::deque<Field> mFields;  // (a deque: a Field& stays valid while more are declared)
    std::vector<Child> mChildren;
    std::function<void(void*)> mOnPresent, mValidate;
};

/// A schema bound to one object: what consumers set values on.
struct Bound {
    const SchemaBase* schema = nullptr;
    void* self = nullptr;
};

/// The declarations of struct T. Accessors are member pointers or callables `X& (T&)`.
template <class T>
class Schema : public SchemaBase {
  public:
    explicit Schema(std::string doc) : SchemaBase(std::move(doc)) {}

    /// Binds the schema to an object.
    Bound bind(T& object) const { return {this, &object}; }

    /// true or false ("on"/"off" as text).
    template <class Get>
    Field& boolean(std::string name, Get get, std::string doc) {
        Field& f = add(std::move(name), Kind::Bool, std::move(doc), "bool", get);
        f.assign = [get](void* s, const Value& v) {
            if (!std::holds_alternative<bool>(v)) throw Invalid("must be true or false");
            ref(get, s) = std::get<bool>(v);
        };
        f.show = [get](const void* s) { return std::string(cref(get, s) ? "true" : "false"); };
        return f;
    }

    /// An integer in [lo, hi].
    template <class Get>
    Field& integer(std::string name, Get get, int lo, int hi, std::string doc, std::string units = {}) {
        Field& f = add(std::move(name), Kind::Int, std::move(doc), "integer", get);
        f.lo = f.uiLo = lo, f.hi = f.uiHi = hi, f.units = std::move(units);
        f.assign = [get, lo, hi](void* s, const Value& v) {
            const double* d = std::get_if<double>(&v);
            // (std::trunc, not a cast to long long: casting a value beyond its range is undefined behaviour.)
            if (!d || !std::isfinite(*d) || *d != std::trunc(*d)) throw Invalid("must be an integer");
            if (*d < lo || *d > hi)
                throw Invalid("must be between " + std::to_string(lo) + " and " + std::to_string(hi));
            ref(get, s) = static_cast<int>(*d);
        };
        f.show = [get](const void* s) { return std::to_string(cref(get, s)); };
        return f;
    }

    /// A real number in [lo, hi].
    template <class Get>
    Field& number(std::string name, Get get, double lo, double hi, std::string doc, std::string units = {}) {
        Field& f = add(std::move(name), Kind::Number, std::move(doc), "number", get);
        f.lo = f.uiLo = lo, f.hi = f.uiHi = hi, f.units = std::move(units);
        f.assign = [get, lo, hi](void* s, const Value& v) {
            const double* d = std::get_if<double>(&v);
            if (!d) throw Invalid("must be a number");
            const float lof = static_cast<float>(lo), hif = static_cast<float>(hi);
            if (!(*d >= lof && *d <= hif))
                throw Invalid("must be between " + formatNumber(lof) + " and " + formatNumber(hif));
            ref(get, s) = static_cast<float>(*d);
        };
        f.show = [get](const void* s) { return formatNumber(cref(get, s)); };
        return f;
    }

    /// One of named values of an enum (or any type), in the order the docs and the panel list them.
    template <class E, class Get>
    Field& choice(std::string name, Get get, std::vector<std::pair<std::string, E>> values, std::string doc) {
        Field& f = add(std::move(name), Kind::Choice, std::move(doc), "", get);
        for (const auto& [n, e] : values) f.choices.push_back(n);
        f.type = join(f.choices, " \\| ");
        auto table = std::make_shared<const std::vector<std::pair<std::string, E>>>(std::move(values));
        f.assign = [get, table](void* s, const Value& v) {
            const std::string* t = std::get_if<std::string>(&v);
            if (!t) throw Invalid("must be a string");
            for (const auto& [n, e] : *table)
                if (n == *t) {
                    ref(get, s) = e;
                    return;
                }
            std::vector<std::string> names;
            for (const auto& entry : *table) names.push_back(entry.first);
            throw Invalid("must be one of " + join(names, ", ") + " (got '" + *t + "')");
        };
        f.show = [get, table](const void* s) {
            for (const auto& [n, e] : *table)
                if (e == cref(get, s)) return n;
            return std::string("?");
        };
        return f;
    }

    /// Free text (a pattern, a dictionary name).
    template <class Get>
    Field& text(std::string name, Get get, std::string doc) {
        Field& f = add(std::move(name), Kind::Text, std::move(doc), "string", get);
        f.assign = [get](void* s, const Value& v) {
            const std::string* t = std::get_if<std::string>(&v);
            if (!t) throw Invalid("must be a string");
            ref(get, s) = *t;
        };
        f.show = [get](const void* s) { return quoted(std::string(cref(get, s))); };
        return f;
    }

    /// A file path (a scene file's relative paths are relative to the file).
    template <class Get>
    Field& path(std::string name, Get get, std::string doc) {
        Field& f = add(std::move(name), Kind::Path, std::move(doc), "path", get);
        f.assign = [get](void* s, const Value& v) {
            const std::string* t = std::get_if<std::string>(&v);
            if (!t) throw Invalid("must be a string");
            if (!t->empty()) ref(get, s) = *t;
        };
        f.show = [get](const void* s) { return quoted(cref(get, s).string()); };
        return f;
    }

    /// Three numbers (a position, a direction); Color: each in [0, 1] in the panel.
    template <class Get>
    Field& vec3(std::string name, Get get, std::string doc, std::string units = {}, bool color = false) {
        Field& f = add(std::move(name), color ? Kind::Color : Kind::Vec3, std::move(doc),
                       color ? "[r, g, b]" : "[x, y, z]", get);
        f.units = std::move(units);
        f.assign = [get](void* s, const Value& v) { ref(get, s) = vec3Of(v); };
        f.show = [get](const void* s) {
            const glm::vec3 c = cref(get, s);
            return "[" + formatNumber(c.x) + ", " + formatNumber(c.y) + ", " + formatNumber(c.z) + "]";
        };
        return f;
    }

    /// "auto" (nullopt) or a number in [lo, hi]; `message` is the error's ending.
    template <class Get>
    Field& autoNumber(std::string name, Get get, double lo, double hi, std::string doc, std::string message,
                      std::string units = {}) {
        Field& f = add(std::move(name), Kind::AutoNumber, std::move(doc), "number or \"auto\"", get);
        f.lo = f.uiLo = lo, f.hi = f.uiHi = hi, f.units = std::move(units);
        f.assign = [get, lo, hi, message](void* s, const Value& v) {
            if (const std::string* t = std::get_if<std::string>(&v); t && *t == "auto") {
                ref(get, s) = std::nullopt;
                return;
            }
            const double* d = std::get_if<double>(&v);
            if (!d || !(*d >= lo && *d <= hi)) throw Invalid(message);
            ref(get, s) = static_cast<float>(*d);
        };
        f.show = [get](const void* s) {
            const auto& o = cref(get, s);
            return o ? formatNumber(*o) : std::string("\"auto\"");
        };
        return f;
    }

    /// Anything else: `set` takes the Value (throwing Invalid), `show` prints it; `type` is the docs' type
    /// column, the accepted forms ("off \\| auto \\| count").
    Field& custom(std::string name, std::string type, std::string doc,
                  std::function<void(T&, const Value&)> set, std::function<std::string(const T&)> show) {
        Field f;
        f.name = std::move(name), f.kind = Kind::Custom, f.doc = std::move(doc), f.type = std::move(type);
        f.assign = [set](void* s, const Value& v) { set(*static_cast<T*>(s), v); };
        f.show = [show](const void* s) { return show(*static_cast<const T*>(s)); };
        mFields.push_back(std::move(f));
        return mFields.back();
    }

    /// Declares the fields of another schema as this one's, reached through `get` (a struct a module owns
    /// inside a larger one: ao::Settings inside the renderer's AO options).
    template <class U, class Get>
    void include(Get get, const Schema<U>& schema) {
        const std::vector<std::string> defaults = schema.defaults();
        for (const Field& inner : schema.fields()) {
            Field f = inner;
            auto to = [get](void* s) -> void* { return &ref(get, s); };
            f.assign = [to, a = inner.assign](void* s, const Value& v) { a(to(s), v); };
            f.show = [to, sh = inner.show](const void* s) { return sh(to(const_cast<void*>(s))); };
            f.address = [to, ad = inner.address](void* s) { return ad(to(s)); };
            if (inner.afterSet) f.afterSet = [to, after = inner.afterSet](void* s) { after(to(s)); };
            mFields.push_back(std::move(f));
        }
    }

    /// A nested object with its own schema.
    template <class U, class Get>
    void child(std::string name, Get get, const Schema<U>& schema) {
        mChildren.push_back({std::move(name), [get](void* s) -> void* { return &ref(get, s); }, &schema});
    }

    /// Runs when the section is present in a scene file, before its keys.
    void onPresent(std::function<void(T&)> f) {
        mOnPresent = [f](void* s) { f(*static_cast<T*>(s)); };
    }
    /// Checks the section after its keys; throw Invalid("key 'x' ...") naming the offending key.
    void onValidate(std::function<void(T&)> f) {
        mValidate = [f](void* s) { f(*static_cast<T*>(s)); };
    }

    std::vector<std::string> defaults() const override {
        T object{};
        std::vector<std::string> out;
        for (const Field& f : mFields) out.push_back(f.show(&object));
        return out;
    }

  private:
    template <class Get>
    static auto& ref(const Get& get, void* s) {
        return std::invoke(get, *static_cast<T*>(s));
    }
    template <class Get>
    static const auto& cref(const Get& get, const void* s) {
        return std::invoke(get, *const_cast<T*>(static_cast<const T*>(s)));
    }
    template <class Get>
    Field& add(std::string name, Kind kind, std::string doc, std::string type, const Get& get) {
        Field f;
        f.name = std::move(name), f.kind = kind, f.doc = std::move(doc), f.type = std::move(type);
        f.address = [get](void* s) -> void* { return &ref(get, s); };
        mFields.push_back(std::move(f));
        return mFields.back();
    }
    static std::string quoted(const std::string& s) { return "\"" + s + "\""; }
    static std::string join(const std::vector<std::string>& v, const std::string& sep) {
        std::string out;
        for (const std::string& s : v) out += (out.empty() ? "" : sep) + s;
        return out;
    }
};

/// One section of a scene (a top-level key of the scene file, "post"), bound to the object it fills.
struct Section {
    std::string name;
    Bound bound;
};

/// Sets the value of `key` ("bloom" or "adaptation.brighten") in a bound schema from text; throws Invalid
/// (unknown key: "is not a setting"). Returns the field set.
const Field& setFromText(const Bound& bound, const std::string& key, const std::string& text);

/// Finds a field by dotted key below a bound schema; null if none. `target` receives its object.
const Field* findField(const Bound& bound, const std::string& key, void** target);

/// The value `text` names in a table of (name, value), or Error("<prefix>unknown <what> 'x' (expected a, b
/// or c)").
template <class E>
E parseName(const std::vector<std::pair<std::string, E>>& names, const std::string& text,
            const std::string& what, const std::string& prefix = {}) {
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i].first == text) return names[i].second;
        list += (i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ")) + names[i].first;
    }
    throw Error(prefix + "unknown " + what + " '" + text + "' (expected " + list + ")");
}

/// The name of `value` in a table of (name, value) ("?" if it has none).
template <class E>
const char* nameOf(const std::vector<std::pair<std::string, E>>& names, E value) {
    for (const auto& [n, v] : names)
        if (v == value) return n.c_str();
    return "?";
}

/// Finds a field by its control name (Field::control) or its key path ("post.bloom") among sections;
/// null if none. `target` receives its object.
const Field* findControl(const std::vector<Section>& sections, const std::string& name, void** target);

/// The reference table of every section, as Markdown (docs/scene-format.md).
std::string markdownReference(const std::vector<std::pair<std::string, const SchemaBase*>>& sections);

}  // namespace arlight::settings
