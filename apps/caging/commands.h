#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace caging::cli {

/// A subcommand: its CLI11 parser and what runs it after parsing. run returns
/// the exit code (0 success, 1 internal error); bad input throws InputError,
/// which main turns into exit code 2.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_cages_command(CLI::App& root);
Command add_query_command(CLI::App& root);
Command add_simplify_command(CLI::App& root);
Command add_robust_command(CLI::App& root);
Command add_combined_command(CLI::App& root);
Command add_silhouette_command(CLI::App& root);
#ifdef CAGING_HAVE_PLANNERS
Command add_check_command(CLI::App& root);
Command add_crosscheck_command(CLI::App& root);
#endif
#ifdef CAGING_HAVE_VALIDATION
Command add_simulate_command(CLI::App& root);
Command add_validate_command(CLI::App& root);
#endif
#ifdef CAGING_HAVE_REPORTS
Command add_report_command(CLI::App& root);
#endif

}  // namespace caging::cli
