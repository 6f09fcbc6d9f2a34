// The `caging` program: one binary, subcommands. Exit codes: 0 success,
// 2 bad input (one line on stderr), 1 internal error, 130 interrupted (SIGINT).
#include <csignal>
#include <exception>
#include <iostream>

#include "caging/cancellation.h"
#include "caging/error.h"
#include "commands.h"

namespace {

// The first Ctrl-C asks the computation to stop at its next poll (it then
// unwinds, writes no result and exits 130); SA_RESETHAND makes a second one
// kill the process at once.
extern "C" void on_interrupt(int /*signal*/) { caging::request_cancellation(); }

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  install_interrupt_handler();
  CLI::App root{"caging: find every cage of a rigid polygon or polyhedron with point fingers"};
  root.set_version_flag("--version", std::string("caging ") + CAGING_VERSION);
  root.require_subcommand(1);
  std::vector<caging::cli::Command> commands{caging::cli::add_cages_command(root),
                                             caging::cli::add_query_command(root)};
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
  } catch (const caging::Cancelled&) {
    std::cerr << "caging: interrupted\n";
    return 130;
  } catch (const caging::InputError& e) {
    std::cerr << "caging: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "caging: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
