#include <iostream>
#include <memory>

#include "caging/io/result_json.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_cages_command(CLI::App& root) {
  auto* app = root.add_subcommand("cages", "all solution sets (cages) of an object, as a table and JSON");
  struct State {
    CageRequest options;
    std::string json;
    bool timing = false;
  };
  auto state = std::make_shared<State>();
  add_cage_options(*app, state->options, /*object_required=*/false);
  app->add_option("--json", state->json, "write the result JSON here");
  app->add_flag("--timing", state->timing, "include wall-clock seconds in the JSON (makes it differ between runs)");
  return {app, [state]() {
            const Scene scene = load_scene_noting_repairs(state->options);
            const CagingRun caging = run_announced(scene, state->options);
            std::cout << format_cage_table(scene, caging.result());
            if (!state->json.empty())
              write_file_atomically(state->json,
                                    dump_json(cages_to_json(caging.result(), scene.object_path, state->timing)));
            return 0;
          }};
}

}  // namespace caging::cli
