// The viewer's controls: `--set` by name, and the renderer's state from them.
#include <algorithm>
#include <cmath>

#include "Viewer.h"
#include "arlight/core/Error.h"
#include "arlight/core/Math.h"

namespace arlight::tool {

const settings::Schema<Controls>& viewerControls() {
    static const settings::Schema<Controls> schema = [] {
        settings::Schema<Controls> s("The viewer's own controls.");
        auto& sh = s.custom(
            "sh", "exact \\| N", "SH projection: exact, or the paper's uniform N x N samples",
            [](Controls& c, const settings::Value& v) {
                if (const std::string* t = std::get_if<std::string>(&v); t && *t == "exact") {
                    c.desc.sh.method = render::ShMethod::Exact;
                    return;
                }
                const double* d = std::get_if<double>(&v);
                if (!d || *d != std::floor(*d) || *d < 1 || *d > 256)
                    throw settings::Invalid("expected exact or a sample count from 1 to 256");
                c.desc.sh.method = render::ShMethod::Uniform;
                c.desc.sh.samples = static_cast<int>(*d);
            },
            [](const Controls& c) {
                return c.desc.sh.method == render::ShMethod::Exact ? std::string("exact")
                                                                   : std::to_string(c.desc.sh.samples);
            });
        sh.choices = {"exact", "2", "8", "16", "32"};
        auto& spin =
            s.number("env.spin", &Controls::spinDegPerSecond, -3600, 3600, "The environment turns", "deg/s");
        spin.uiLo = -90, spin.uiHi = 90;
        s.boolean("animate", &Controls::animate, "A deforming mesh moves");
        s.boolean("panel", &Controls::panel, "The panel is shown (H)");
        return s;
    }();
    return schema;
}

// NAME=VALUE for one control: the viewer's own, or a scene setting by its control name or key path.
void Viewer::applySetting(const std::string& assignment) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string::npos) throw Error("--set: expected NAME=VALUE, got '" + assignment + "'");
    const std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
    void* target = &mControls;
    const settings::Field* f = viewerControls().find(key);
    if (!f) f = settings::findControl(render::sceneSections(mControls.desc), key, &target);
    if (!f) throw Error("--set: unknown control '" + key + "' (see docs/viewer.md)");
    try {
        f->set(target, settings::fromText(*f, value));
    } catch (const settings::Invalid& e) {
        throw Error("--set " + key + ": " + e.what());
    }
    mDirty = true;
}

// Pushes the controls to the renderer (cheap setters only; the AO and maps redo themselves when their
// inputs change).
void Viewer::applyControls() {
    if (!mDirty) return;
    mDirty = false;
    render::Renderer& r = *mRenderer;
    const render::SceneDesc& d = mControls.desc;
    r.setShProjection(d.sh.method, std::max(1, d.sh.samples), mScene.shWindow);
    r.setAmbientOcclusion(d.ao);
    r.setShadows(d.shadows);
    r.setGroundEnvironmentShadow(d.ground.environmentShadow);
    r.setGroundLightsObject(d.ground.lightsObject);
    r.setMaterialOverride(d.material.enabled ? std::optional(render::materialOverride(d.material))
                                             : std::nullopt);
    r.setPost(render::postSettings(d), d.post.brighten, d.post.darken);
    mScene.environmentSettings.rotation = static_cast<float>(d.environment.rotationDegrees * PI / 180.0);
    mScene.environmentSettings.intensity = std::max(1e-6f, d.environment.intensity);  // (the match scales it)
    r.setEnvironmentRotation(mScene.environmentSettings.rotation);
    r.setEnvironmentIntensity(mScene.environmentSettings.intensity);
}

}  // namespace arlight::tool
