// pmtok: turn triangle meshes into progressive-mesh token sequences and back.
#include <exception>
#include <iostream>
#include <new>

#include "common.hpp"
#include "pmtok/error.hpp"

namespace {

std::string usage_failure(const CLI::App* app, const CLI::Error& e) {
    // Point at the help of the subcommand being parsed, if any.
    std::string name = app->get_name();
    for (;;) {
        const auto selected = app->get_subcommands();
        if (selected.empty()) break;
        app = selected.back();
        name += " " + app->get_name();
    }
    return "pmtok: " + std::string(e.what()) + "\nRun '" + name + " --help' for more information.\n";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace pmtok::cli;
    const std::string version = std::string("pmtok ") + pmtok::version();
    CLI::App app{version +
                     " - progressive-mesh token sequences: encode triangle meshes as a base mesh plus vertex "
                     "splits, decode them back, check round trips and measure compression.",
                 "pmtok"};
    app.set_version_flag("--version", version, "Print the version and exit");
    app.failure_message(usage_failure);
    app.require_subcommand(1);
    const std::string exit_codes =
        "Exit codes: 0 success, 1 usage error, 2 input unreadable or output unwritable, 3 the input mesh "
        "was rejected, 4 verification failed, 5 this build lacks the feature (view without three.js).";
    app.footer(exit_codes);  // inherited by the subcommands

    std::vector<Command> commands = {add_info(app),  add_encode(app), add_decode(app),  add_roundtrip(app),
                                     add_stats(app), add_lod(app),    add_dataset(app), add_view(app)};
    app.footer(exit_codes + "\nRun 'pmtok SUBCOMMAND --help' for the options of a subcommand.");

    // CLI11 reports a misspelt subcommand as "a subcommand is required"; name it instead.
    if (argc > 1 && argv[1][0] != '-') {
        const std::string name = argv[1];
        bool known = false;
        std::string names;
        for (const Command& c : commands) {
            known = known || c.app->check_name(name);
            names += (names.empty() ? "" : ", ") + c.app->get_name();
        }
        if (!known) {
            print_error("unknown subcommand '" + name + "' (" + names + ")");
            std::cerr << "Run 'pmtok --help' for more information.\n";
            return kExitUsage;
        }
    }

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? kExitOk : kExitUsage;
    }

    try {
        for (const Command& c : commands)
            if (c.app->parsed()) return c.run();
        print_error("no subcommand given");
        return kExitUsage;
    } catch (const Failure& f) {
        print_error(f.what());
        return f.code();
    } catch (const pmtok::Error& e) {
        print_error(e.what());
        return e.kind() == pmtok::ErrorKind::invalid_argument ? kExitUsage : kExitInput;
    } catch (const std::bad_alloc&) {
        print_error("out of memory");
        return kExitInput;
    } catch (const std::exception& e) {
        print_error(std::string("internal error: ") + e.what());
        return kExitInput;
    }
}
