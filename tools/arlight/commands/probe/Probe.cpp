// `arlight probe`: the light-probe tools, one subcommand a file.
#include <utility>
#include <vector>

#include "../../Commands.h"

namespace arlight::tool {

Action addProbeConvertCommand(CLI::App& probe);
Action addProbeLightsCommand(CLI::App& probe);
Action addProbeIrradianceCommand(CLI::App& probe);
Action addProbeMergeCommand(CLI::App& probe);
Action addProbeUnwrapCommand(CLI::App& probe);
Action addProbeBakeCommand(CLI::App& probe);
Action addProbeFromArcoreCommand(CLI::App& probe);

Action addProbeCommand(CLI::App& app) {
    CLI::App* probe = app.add_subcommand("probe", "Light probe tools");
    probe->require_subcommand(1);
    std::vector<std::pair<CLI::App*, Action>> subcommands;
    for (Action (*add)(CLI::App&) :
         {addProbeConvertCommand, addProbeLightsCommand, addProbeIrradianceCommand, addProbeMergeCommand,
          addProbeUnwrapCommand, addProbeBakeCommand, addProbeFromArcoreCommand}) {
        Action action = add(*probe);
        subcommands.emplace_back(probe->get_subcommands({}).back(), std::move(action));
    }
    return [subcommands]() {
        for (const auto& [sub, action] : subcommands)
            if (sub->parsed()) return action();
        return 2;
    };
}

}  // namespace arlight::tool
