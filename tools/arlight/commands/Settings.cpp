// `arlight settings`: the reference of every declared setting, as Markdown (the tables of
// docs/scene-format.md and docs/viewer.md are this command's output).
#include <cstdio>
#include <memory>
#include <string>

#include "../Commands.h"
#include "../viewer/Viewer.h"
#include "arlight/render/SceneFile.h"

namespace arlight::tool {

namespace {

// The viewer's controls: its own, then every scene setting that has a control name.
std::string viewerReference() {
    std::string out = "| control | scene key | type | meaning |\n|---|---|---|---|\n";
    for (const settings::Field& f : viewerControls().fields())
        out += "| `" + f.name + "` | | " + f.type + " | " + f.doc + " |\n";
    render::SceneDesc desc;
    for (const settings::Section& s : render::sceneSections(desc)) {
        const auto rows = [&](const settings::SchemaBase& schema, const std::string& prefix,
                              auto&& self) -> void {
            for (const settings::Field& f : schema.fields())
                if (!f.control.empty())
                    out += "| `" + f.control + "` | `" + prefix + f.name + "` | " + f.type + " | " + f.doc +
                           " |\n";
            for (const settings::Child& c : schema.children()) self(*c.schema, prefix + c.name + ".", self);
        };
        rows(*s.bound.schema, s.name + ".", rows);
    }
    return out;
}

}  // namespace

Action addSettingsCommand(CLI::App& app) {
    auto viewer = std::make_shared<bool>(false);
    CLI::App* cmd = app.add_subcommand(
        "settings",
        "Print the reference of every scene setting (key, type, default, meaning, flag) as Markdown;\n"
        "--viewer: the viewer's controls (the names `arlight view --set` takes)");
    cmd->add_flag("--viewer", *viewer, "The viewer's controls instead");
    return [viewer]() {
        std::fputs((*viewer ? viewerReference() : render::sceneReference()).c_str(), stdout);
        return 0;
    };
}

}  // namespace arlight::tool
