#include "Commands.h"

namespace arlight::tool {

std::span<const Command> commands() {
    static const Command table[] = {{"render", addRenderCommand},   {"view", addViewCommand},
                                    {"tonemap", addTonemapCommand}, {"sh", addShCommand},
                                    {"probe", addProbeCommand},     {"ao", addAoCommand},
                                    {"pose", addPoseCommand},       {"bench", addBenchCommand},
                                    {"diff", addDiffCommand},       {"settings", addSettingsCommand}};
    return table;
}

}  // namespace arlight::tool
