#pragma once
// A scene loaded for a request and the run on it, as `caging cages OBJECT`
// makes them (for the suites that look at the scene and the run together).
#include <string>
#include <utility>

#include "caging/run/caging_run.h"

namespace caging::test {

struct RunOf {
  Scene scene;
  CagingRun run;
  RunOf(const std::string& path, CageRequest request)
      : scene([&] {
          request.object = path;
          return load_scene_for(request);
        }()),
        run(scene, [&] {
          request.object = path;
          return request;
        }()) {}
};

}  // namespace caging::test
