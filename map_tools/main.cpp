// adit-map: tools for the people who build and check mine maps.

#include <CLI/CLI.hpp>
#include <csignal>
#include <exception>
#include <iostream>

#include "adit/io/read.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  // A write past `ulimit -f` then fails with EFBIG, an error naming the file, not a kill.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "adit-map: build, georeference, pack and inspect the point cloud maps that Adit "
      "localizes against."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "adit-map 0.1.0");
  adit::map_tools::add_info_command(app);
  adit::map_tools::add_simulate_command(app);
  adit::map_tools::add_georef_command(app);
  adit::map_tools::add_pack_command(app);
  adit::map_tools::add_inspect_command(app);
  adit::map_tools::add_align_command(app);
  adit::map_tools::add_build_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand already said what went wrong
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, version or the usage error
    return rc == 0 ? adit::map_tools::ok : adit::map_tools::usage;
  } catch (const adit::io::ReadError& e) {
    std::cerr << "adit-map: error: " << e.what() << '\n';
    return adit::map_tools::usage;
  } catch (const std::exception& e) {
    std::cerr << "adit-map: error: " << e.what() << '\n';
    return adit::map_tools::failure;
  }
  return adit::map_tools::ok;
}
