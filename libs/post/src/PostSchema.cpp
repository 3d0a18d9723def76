// The post chain's settings, declared once (core/Settings.h).
#include "arlight/post/Post.h"

namespace arlight::post {

namespace {

// The glare streaks and the eye's adaptation.
void declareGlareAndAdaptation(settings::Schema<PostOptions>& s) {
    auto& glare = s.custom(
        "glare", "off \\| cross \\| snow \\| sunny",
        "Kawase streaks: `off`, `cross` (4), `snow` (6, chromatic), `sunny` (8, chromatic)",
        [](PostOptions& p, const settings::Value& v) {
            const std::string* t = std::get_if<std::string>(&v);
            if (!t) throw settings::Invalid("must be a string");
            for (const auto& [n, e] : glarePresetNames())
                if (n == *t) {
                    const float strength = p.settings.glare.strength;
                    p.settings.glare = glarePreset(e);
                    p.settings.glare.strength = strength;
                    return;
                }
            throw settings::Invalid("must be one of off, cross, snow, sunny (got '" + *t + "')");
        },
        [](const PostOptions& p) {
            for (const auto& [n, e] : glarePresetNames())
                if (e == p.settings.glare.preset) return n;
            return std::string("?");
        });
    glare.flag = "--glare", glare.control = "glare";
    for (const auto& entry : glarePresetNames()) glare.choices.push_back(entry.first);
    auto& glareStrength = s.number(
        "glareStrength", [](PostOptions & p) -> auto& { return p.settings.glare.strength; }, 0.0, 10.0,
        "The streaks added times this");
    glareStrength.uiHi = 1.0, glareStrength.control = "glare.strength";
    static settings::Schema<PostOptions> adaptation(
        "Eye-adaptation half-lives, used over `--frames` sequences.");
    auto& brighten = adaptation.number("brighten", &PostOptions::brighten, 1e-3, 1e4,
                                       "Half-life toward a brighter frame", "s");
    brighten.uiLo = 0.01, brighten.uiHi = 5.0, brighten.control = "adapt.brighten";
    auto& darken =
        adaptation.number("darken", &PostOptions::darken, 1e-3, 1e4, "Half-life toward a darker frame", "s");
    darken.uiLo = 0.01, darken.uiHi = 5.0, darken.control = "adapt.darken";
    s.child(
        "adaptation", [](PostOptions& p) -> PostOptions& { return p; }, adaptation);
}

}  // namespace

const settings::Schema<PostOptions>& postSchema() {
    static const settings::Schema<PostOptions> schema = [] {
        settings::Schema<PostOptions> s(
            "The post chain on every frame ([post.md](post.md)): exposure, bloom, glare, tone curve; "
            "`output.exposure` is its EV. Absent: on with these defaults, but off over a background plate "
            "unless the section or `--post on` asks for it.");
        auto& enabled = s.boolean("enabled", &PostOptions::enabled,
                                  "The post chain on; off: the HDR frame times 2^EV, clamped");
        enabled.flag = "--post", enabled.control = "post";
        auto& op = s.choice(
            "operator", [](PostOptions & p) -> auto& { return p.settings.exposure.op; }, toneOperatorNames(),
            "Tone curve: `reinhard`, `aces` (Hill's fit), `neutral` (Khronos PBR Neutral), `linear`");
        op.flag = "--operator", op.control = "operator";
        auto& key = s.autoNumber(
            "key", [](PostOptions & p) -> auto& { return p.settings.exposure.key; }, 1e-9, 1e9,
            "Reinhard's key; `auto` estimates it from the 1st and 99th percentiles (Reinhard 2002 JGT)",
            "must be \"auto\" or a positive number");
        key.flag = "--key", key.control = "key", key.uiLo = 0.02, key.uiHi = 1.0, key.uiAuto = 0.18;
        auto& white = s.autoNumber(
            "white", [](PostOptions & p) -> auto& { return p.settings.exposure.white; }, 1e-9, 1e9,
            "Reinhard's white point in exposed units; `auto`: 1.5 * 2^(dynamic range in stops - 5)",
            "must be \"auto\" or a positive number");
        white.flag = "--white", white.control = "white", white.uiLo = 0.5, white.uiHi = 64.0,
        white.uiAuto = 8.0;
        s.choice(
             "exposure", [](PostOptions & p) -> auto& { return p.settings.exposure.manual; },
             std::vector<std::pair<std::string, bool>>{{"auto", false}, {"manual", true}},
             "`auto`: metered, scale = key / log-average luminance, `output.exposure` an EV compensation; "
             "`manual`: scale 2^`output.exposure`")
            .control = "exposure";
        auto& samples = s.integer(
            "samples", [](PostOptions & p) -> auto& { return p.settings.exposure.sampleGrid; }, 0, 4096,
            "Metering on an N x N grid of pixels (the paper's 64; at most one a pixel on each axis); 0: "
            "every "
            "pixel");
        samples.flag = "--samples";
        auto& bloom = s.choice(
            "bloom", [](PostOptions & p) -> auto& { return p.settings.bloom.mode; }, bloomModeNames(),
            "`off`, `paper` (bright pass, blurs at 1/4 and 1/8 of the frame, added) or `modern` "
            "(Jimenez 2014, energy-conserving)");
        bloom.flag = "--bloom", bloom.control = "bloom";
        auto& bloomStrength = s.number(
            "bloomStrength", [](PostOptions & p) -> auto& { return p.settings.bloom.strength; }, 0.0, 10.0,
            "Paper bloom: the blur added times this (the modern mix weight follows it)");
        bloomStrength.uiHi = 2.0, bloomStrength.control = "bloom.strength";
        bloomStrength.afterSet = [](void* self) {
            auto& b = static_cast<PostOptions*>(self)->settings.bloom;
            b.weight = std::min(1.0f, b.strength * BloomSettings{}.weight / BloomSettings{}.strength);
        };
        declareGlareAndAdaptation(s);
        s.example =
            R"("post": {"operator": "aces", "key": "auto", "white": "auto", "bloom": "paper", "glare": "cross"})";
        return s;
    }();
    return schema;
}

}  // namespace arlight::post
