// arlight: photorealistic lighting for augmented reality (Pessoa et al., SVR 2008, and beyond).
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "Commands.h"
#include "arlight/core/AtomicFile.h"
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
    std::map<std::string, tool::Action> actions;
    for (const tool::Command& c : tool::commands()) actions.emplace(c.name, c.add(app));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    if (verbose) log::setLevel(log::Level::Debug);
    installInterruptCleanup();  // Ctrl-C or TERM while an output is written leaves no partial file
    try {
        return actions.at(app.get_subcommands().front()->get_name())();
    } catch (const Error& e) {
        std::fprintf(stderr, "arlight: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "arlight: internal error: %s\n", e.what());
        return 3;
    }
}
