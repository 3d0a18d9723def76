// The ImGui panel: every widget is a declared setting (the scene's or the viewer's), drawn by its kind.
#include <algorithm>
#include <cmath>
#include <optional>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "Viewer.h"

namespace arlight::tool {
namespace fs = std::filesystem;

namespace {

// A choice: the combo of its names; the current one is what the field shows.
bool choiceWidget(const char* label, const settings::Field& f, void* self) {
    const std::string current = f.show(self);
    bool changed = false;
    if (ImGui::BeginCombo(label, current.c_str())) {
        for (const std::string& c : f.choices)
            if (ImGui::Selectable(c.c_str(), c == current)) {
                f.set(self, settings::fromText(f, c));
                changed = true;
            }
        ImGui::EndCombo();
    }
    return changed;
}

// The widget of one field, by its kind; true when the value changed.
bool widget(const char* label, const settings::Field& f, void* self) {
    void* member = f.address ? f.address(self) : nullptr;
    const float lo = static_cast<float>(f.uiLo), hi = static_cast<float>(f.uiHi);
    const ImGuiSliderFlags flags = f.uiLog ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
    bool changed = false;
    switch (f.kind) {
        case settings::Kind::Bool:
            changed = ImGui::Checkbox(label, static_cast<bool*>(member));
            break;
        case settings::Kind::Int:
            changed = ImGui::SliderInt(label, static_cast<int*>(member), static_cast<int>(lo),
                                       static_cast<int>(hi));
            break;
        case settings::Kind::Number:
            changed = ImGui::SliderFloat(label, static_cast<float*>(member), lo, hi, "%.3g", flags);
            break;
        case settings::Kind::Color:
        case settings::Kind::Vec3:
            changed = ImGui::ColorEdit3(label, static_cast<float*>(member));
            break;
        case settings::Kind::AutoNumber: {
            auto* value = static_cast<std::optional<float>*>(member);
            float v = value->value_or(static_cast<float>(f.uiAuto));
            if (ImGui::SliderFloat(label, &v, lo, hi, "%.3g", flags)) *value = v, changed = true;
            break;
        }
        case settings::Kind::Choice:
        case settings::Kind::Custom:
            return f.choices.empty() ? false : choiceWidget(label, f, self);
        case settings::Kind::Text:
        case settings::Kind::Path:
            ImGui::TextDisabled("%s: %s", label, f.show(self).c_str());
            break;
    }
    if (changed && f.afterSet) f.afterSet(self);
    return changed;
}

}  // namespace

void Viewer::drawPanel() {
    // Each row: the label, and the control it draws (the viewer's own or a scene setting's).
    const std::vector<settings::Section> sections = render::sceneSections(mControls.desc);
    const auto rows = [&](std::initializer_list<std::pair<const char*, const char*>> list) {
        bool changed = false;
        for (const auto& [label, name] : list) {
            void* target = &mControls;
            const settings::Field* f = viewerControls().find(name);
            if (!f) f = settings::findControl(sections, name, &target);
            if (f) changed |= widget(label, *f, target);
        }
        return changed;
    };
    bool changed = false;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(340, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("arlight");
    ImGui::Text("%.1f ms  %.1f FPS  %dx%d", mFrameMs, mFrameMs > 0 ? 1000.0 / mFrameMs : 0.0, mScene.width,
                mScene.height);
    ImGui::TextDisabled("%s", mGlRenderer.c_str());
    if (!mStatus.empty()) {
        if (mStatusError) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
        ImGui::TextWrapped("%s", mStatus.c_str());
        if (mStatusError) ImGui::PopStyleColor();
    }
    mPassesShown = ImGui::CollapsingHeader("Passes (ms: fenced wall clock / GL timer query)");
    if (mPassesShown)
        for (std::size_t i = 0; i < mWall.passes.size(); ++i)
            ImGui::Text("%-18s %7.2f / %7.2f", mWall.passes[i].name.c_str(), mWall.passes[i].ms,
                        i < mGpu.passes.size() ? mGpu.passes[i].ms : 0.0);
    if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
        const auto picker = [&](const char* label, std::vector<fs::path>& choices, const fs::path& current) {
            const std::string shown = current.empty() ? std::string("(none)") : current.filename().string();
            if (ImGui::BeginCombo(label, shown.c_str())) {
                for (const fs::path& p : choices)
                    if (ImGui::Selectable(p.filename().string().c_str(), p == current)) drop({p.string()});
                ImGui::EndCombo();
            }
        };
        picker("environment", mEnvChoices, mDesc.environment.file);
        picker("model", mModelChoices, mDesc.model.file);
        ImGui::TextDisabled(
            "drop a scene, model or probe on the window\n(a video, or a picture with Shift: the background)");
        if (ImGui::Button("reset camera (R)")) resetCamera();
        ImGui::SameLine();
        if (ImGui::Button("screenshot (S)")) onKey(GLFW_KEY_S, GLFW_PRESS);
    }
    if (ImGui::CollapsingHeader("Environment", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= rows({{"rotation (deg)", "env.rotation"},
                         {"spin (deg/s)", "env.spin"},
                         {"intensity", "env.intensity"},
                         {"SH projection", "sh"},
                         {"shadowed lights", "shadows"}});
    if (ImGui::CollapsingHeader("Ambient occlusion", ImGuiTreeNodeFlags_DefaultOpen)) {
        changed |= rows({{"AO", "ao"},
                         {"method", "ao.method"},
                         {"passes", "ao.passes"},
                         {"bounces", "ao.bounce"},
                         {"rays", "ao.rays"},
                         {"sky", "ground.sky"}});
        if (mScene.deformation.kind != render::DeformKind::None) rows({{"animate the mesh", "animate"}});
    }
    if (ImGui::CollapsingHeader("Material", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= rows({{"override the model's", "material"},
                         {"albedo", "material.albedo"},
                         {"roughness", "material.roughness"},
                         {"metallic", "material.metallic"}});
    if (ImGui::CollapsingHeader("Lens and exposure", ImGuiTreeNodeFlags_DefaultOpen))
        changed |= rows({{"post chain", "post"},
                         {"tone curve", "operator"},
                         {"exposure", "exposure"},
                         {"key", "key"},
                         {"EV", "ev"},
                         {"adapt up (s)", "adapt.brighten"},
                         {"adapt down (s)", "adapt.darken"},
                         {"bloom", "bloom"},
                         {"bloom strength", "bloom.strength"},
                         {"glare", "glare"},
                         {"glare strength", "glare.strength"}});
    ImGui::TextDisabled(
        "drag: orbit  right/middle: pan  wheel: zoom\nS: screenshot  R: reset  H: panel  Esc: quit");
    ImGui::End();
    if (changed) mDirty = true;
}

}  // namespace arlight::tool
