#pragma once
// Subcommands of adit-map. Each registers itself on the app and runs from its callback;
// errors propagate as exceptions that main() turns into a message and an exit code.

namespace CLI {
class App;
}

namespace adit::map_tools {

/// Exit codes shared by every subcommand.
enum Exit : int { ok = 0, failure = 1, usage = 2 };

void add_info_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_georef_command(CLI::App& app);
void add_pack_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_align_command(CLI::App& app);
void add_build_command(CLI::App& app);

}  // namespace adit::map_tools
