// Ambient occlusion's settings, declared once (core/Settings.h).
#include "arlight/ao/Occlusion.h"

namespace arlight::ao {

const std::vector<std::pair<std::string, Method>>& methodNames() {
    static const std::vector<std::pair<std::string, Method>> names = {{"pairs", Method::Pairs},
                                                                      {"tree", Method::Tree}};
    return names;
}
const std::vector<std::pair<std::string, ShadowModel>>& shadowModelNames() {
    static const std::vector<std::pair<std::string, ShadowModel>> names = {
        {"bunnell", ShadowModel::Bunnell}, {"disc", ShadowModel::Disc}, {"triangle", ShadowModel::Triangle}};
    return names;
}
const std::vector<std::pair<std::string, PassBlend>>& passBlendNames() {
    static const std::vector<std::pair<std::string, PassBlend>> names = {{"last", PassBlend::Last},
                                                                         {"average", PassBlend::Average},
                                                                         {"weighted", PassBlend::Weighted},
                                                                         {"minmax", PassBlend::MinMax}};
    return names;
}
const std::vector<std::pair<std::string, EmitterSide>>& emitterSideNames() {
    static const std::vector<std::pair<std::string, EmitterSide>> names = {{"back", EmitterSide::Back},
                                                                           {"front", EmitterSide::Front}};
    return names;
}

const settings::Schema<Settings>& settingsSchema() {
    static const settings::Schema<Settings> schema = [] {
        settings::Schema<Settings> s(
            "Dynamic ambient occlusion of the object (Bunnell's surfels, "
            "[ambient-occlusion.md](ambient-occlusion.md)), recomputed every frame the mesh moves.");
        s.choice("method", &Settings::method, methodNames(),
                 "`pairs` (all pairs, O(n^2)) or `tree` (disc hierarchy, O(n log n))")
            .flag = "--ao-method";
        s.integer("passes", &Settings::passes, 1, 3,
                  "Pass k weights each emitter by its own accessibility from pass k-1")
            .flag = "--ao-passes";
        s.choice("shadow", &Settings::shadow, shadowModelNames(),
                 "`bunnell` (the paper's disc term), `disc` (cosine-weighted disc form factor), `triangle` "
                 "(exact triangle form factors near the receiver, discs beyond)")
            .flag = "--ao-shadow";
        s.choice("blend", &Settings::blend, passBlendNames(),
                 "How the last two passes combine: `last`, `average`, `weighted` (0.4 previous + 0.6 last), "
                 "`minmax` (0.7 min + 0.3 max)")
            .flag = "--ao-blend";
        s.choice("side", &Settings::emitterSide, emitterSideNames(),
                 "Which face of a surfel blocks light: `back` (Bunnell; closed meshes) or `front` (open "
                 "single-sided surfaces such as a terrain)")
            .flag = "--ao-side";
        s.number("opening", &Settings::opening, 1.01, 1e6,
                 "Tree: a node is used whole when the receiver is farther than this many node radii")
            .flag = "--ao-opening";
        s.number("blendBand", &Settings::blendBand, 0.0, 10.0,
                 "Tree: node and children mixed by a smoothstep from `opening` to `opening * (1 + "
                 "blendBand)` radii, so animation does not pop");
        s.number("nearDistance", &Settings::nearDistance, 0.0, 1e3,
                 "Triangle: exact form factors for emitters within this many disc radii (blended out by 1.5 "
                 "times that)");
        return s;
    }();
    return schema;
}

}  // namespace arlight::ao
