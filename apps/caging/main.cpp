// The `caging` program: one binary, subcommands. Exit codes: 0 success,
// 2 bad input (one line on stderr), 1 internal error, 130 interrupted (SIGINT).
#include <csignal>
#include <ctime>
#include <exception>
#include <iostream>

#include <unistd.h>

#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "commands.h"
#include "progress_display.h"

namespace {

constexpr char kInterrupted[] = "caging: interrupted\n";

// Armed by the first Ctrl-C: if unwinding (freeing a roadmap of millions of
// entries, or a huge result) takes longer than this, leave without it.
constexpr long kWatchdogNanoseconds = 500'000'000;
timer_t watchdog;
bool have_watchdog = false;

extern "C" void on_watchdog(int /*signal*/) {
  // Async-signal-safe only. No result was written: write_file_atomically
  // refuses to start once cancellation is requested.
  (void)!::write(STDERR_FILENO, kInterrupted, sizeof kInterrupted - 1);
  ::_exit(130);
}

// The first Ctrl-C asks the computation to stop at its next poll (it then
// unwinds, writes no result and exits 130); SA_RESETHAND makes a second one
// kill the process at once.
extern "C" void on_interrupt(int /*signal*/) {
  caging::request_cancellation();
  if (have_watchdog) {
    itimerspec when{};
    when.it_value.tv_nsec = kWatchdogNanoseconds;
    timer_settime(watchdog, 0, &when, nullptr);
  }
}

void install_interrupt_handler() {
  struct sigaction alarm {};
  alarm.sa_handler = on_watchdog;
  sigemptyset(&alarm.sa_mask);
  sigaction(SIGALRM, &alarm, nullptr);
  sigevent event{};
  event.sigev_notify = SIGEV_SIGNAL;
  event.sigev_signo = SIGALRM;
  have_watchdog = timer_create(CLOCK_MONOTONIC, &event, &watchdog) == 0;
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
                                             caging::cli::add_query_command(root),
                                             caging::cli::add_simplify_command(root),
                                             caging::cli::add_robust_command(root),
                                             caging::cli::add_combined_command(root),
                                             caging::cli::add_silhouette_command(root)};
#ifdef CAGING_HAVE_PLANNERS
  commands.push_back(caging::cli::add_check_command(root));
  commands.push_back(caging::cli::add_crosscheck_command(root));
#endif
#ifdef CAGING_HAVE_VALIDATION
  commands.push_back(caging::cli::add_simulate_command(root));
  commands.push_back(caging::cli::add_validate_command(root));
#endif
#ifdef CAGING_HAVE_REPORTS
  commands.push_back(caging::cli::add_report_command(root));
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
  caging::cli::install_progress_display();
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const caging::Cancelled&) {
    sigset_t alarm;  // unwound in time: the watchdog must not print a second line
    sigemptyset(&alarm);
    sigaddset(&alarm, SIGALRM);
    sigprocmask(SIG_BLOCK, &alarm, nullptr);
    std::cerr << kInterrupted;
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
