// Inputs found by the libFuzzer targets (fuzz/) that once crashed, leaked, hung
// or escaped with an exception other than caging::InputError. Every file under
// tests/data/fuzz_regressions/ must load to a valid object or be rejected with
// an InputError, exactly as the fuzz targets demand:
//   *.json that is a scene (has "object")  -> caging::load_scene
//   *.json, *.off, *.obj, *.stl             -> caging::load_object
//   placements/*                            -> `caging query SQUARE --placements FILE` (exit 0 or 2)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "caging/io/scene.h"

namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CAGING_TEST_DATA_DIR) / "fuzz_regressions";

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "README.md") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// "" when the file loads to an object or is rejected with an InputError; else what went wrong.
std::string load_outcome(const fs::path& file) {
  try {
    if (caging::is_scene_file(file.string())) {
      const caging::Scene scene = caging::load_scene(file.string());
      if (scene.object.dimension != 2 && scene.object.dimension != 3) return "scene object of dimension neither 2 nor 3";
    } else {
      const caging::Object object = caging::load_object(file.string());
      if (object.dimension == 2 && object.polygons.empty()) return "2D object without polygons";
      if (object.dimension == 3 && object.mesh.triangles.empty()) return "3D object without triangles";
    }
    return "";
  } catch (const caging::InputError&) {
    return "";
  } catch (const std::exception& e) {
    return std::string("exception other than InputError: ") + e.what();
  } catch (...) {
    return "non-standard exception";
  }
}

TEST(FuzzRegressions, EveryObjectOrSceneFileLoadsOrIsAnInputError) {
  const auto files = files_in(kDir);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    EXPECT_EQ(load_outcome(file), "");
  }
}

TEST(FuzzRegressions, EveryPlacementsFileIsAcceptedOrExitsTwo) {
  const fs::path object = fs::path(CAGING_TEST_DATA_DIR) / "good" / "square.json";
  const fs::path scratch = fs::temp_directory_path() / ("caging_fuzz_regressions_" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  for (const auto& file : files_in(kDir / "placements")) {
    SCOPED_TRACE(file.string());
    const fs::path err = scratch / "err.txt";
    const std::string cmd = std::string(CAGING_BINARY) + " query " + object.string() + " --placements " +
                            file.string() + " >/dev/null 2>" + err.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal";
    const int code = WEXITSTATUS(status);
    std::ifstream in(err);
    std::ostringstream message;
    message << in.rdbuf();
    // 0: every placement read; 2: a clean input error. 1 is an internal error (an escaped exception).
    EXPECT_TRUE(code == 0 || code == 2) << "exit code " << code << ": " << message.str();
  }
  std::error_code ec;
  fs::remove_all(scratch, ec);
}

// get<int>() used to wrap 4294967298 to 2, so this scene was silently accepted.
TEST(FuzzRegressions, SceneFingerCountDoesNotWrap) {
  const fs::path dir = fs::temp_directory_path() / ("caging_fuzz_scene_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(fs::path(CAGING_TEST_DATA_DIR) / "good" / "square.json", dir / "square.json",
                fs::copy_options::overwrite_existing);
  for (const char* fingers : {"4294967298", "18446744073709551618", "-4294967294"}) {
    SCOPED_TRACE(fingers);
    std::ofstream(dir / "scene.json") << R"({"object": "square.json", "fingers": )" << fingers << "}";
    try {
      (void)caging::load_scene((dir / "scene.json").string());
      ADD_FAILURE() << "accepted";
    } catch (const caging::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("fingers"), std::string::npos) << e.what();
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}

}  // namespace
