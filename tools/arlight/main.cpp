// arlight: photorealistic lighting for augmented reality (Pessoa et al., SVR 2008, and beyond).
#include <cstdio>
#include <exception>
#include <iterator>

#include "Commands.h"
#include "arlight/core/Error.h"
#include "arlight/core/Log.h"

int main(int argc, char** argv) {
    using namespace arlight;
    CLI::App app{
        "arlight: inserts virtual objects into real scenes, lit by HDR light probes.\n"
        "Image based lighting (9-term SH irradiance + GGX-prefiltered reflections) after Pessoa et al. "
        "2008."};
    app.require_subcommand(1);
    // Command-line mistakes are one line too, like every other error.
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return std::string("arlight: ") + e.what() + " (see --help)\n";
    });
    bool verbose = false;
    app.add_flag("-v,--verbose", verbose, "Print debug messages (GL renderer, timings)");
    const tool::Action actions[] = {
        tool::addRenderCommand(app), tool::addShCommand(app),   tool::addProbeCommand(app),
        tool::addBenchCommand(app),  tool::addAoCommand(app),   tool::addTonemapCommand(app),
        tool::addPoseCommand(app),   tool::addViewCommand(app), tool::addDiffCommand(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    if (verbose) log::setLevel(log::Level::Debug);
    try {
        const CLI::App* sub = app.get_subcommands().front();
        const char* names[] = {"render", "sh", "probe", "bench", "ao", "tonemap", "pose", "view", "diff"};
        static_assert(std::size(names) == std::size(actions), "one name per subcommand");
        for (std::size_t i = 0; i < std::size(names); ++i)
            if (sub->get_name() == names[i]) return actions[i]();
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "arlight: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "arlight: internal error: %s\n", e.what());
        return 3;
    }
}
