// The `caging` program: one binary, subcommands. Exit codes: 0 success,
// 2 bad input (one line on stderr), 1 internal error.
#include <exception>
#include <iostream>

#include "caging/error.h"
#include "commands.h"

int main(int argc, char** argv) {
  CLI::App root{"caging: find every cage of a rigid polygon or polyhedron with point fingers"};
  root.set_version_flag("--version", std::string("caging ") + CAGING_VERSION);
  root.require_subcommand(1);
  std::vector<caging::cli::Command> commands{caging::cli::add_cages_command(root),
                                             caging::cli::add_query_command(root),
                                             caging::cli::add_simplify_command(root)};
#ifdef CAGING_HAVE_PLANNERS
  commands.push_back(caging::cli::add_check_command(root));
  commands.push_back(caging::cli::add_crosscheck_command(root));
#endif
#ifdef CAGING_HAVE_VALIDATION
  commands.push_back(caging::cli::add_simulate_command(root));
#endif
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "caging: " << e.what() << "\n";
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const caging::InputError& e) {
    std::cerr << "caging: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "caging: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
