#include "caging/io/placements.h"

#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "caging/geometry/loaders.h"
#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "io/parse_number.h"

namespace caging {

Placement parse_placement(const std::string& text, int dimension, int fingers) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  int index = 0;
  while (std::getline(ss, item, ',')) {
    ++index;
    const std::optional<double> v = internal::whole_number<double>(item, /*trailing_space=*/true);
    if (!v) throw InputError("--placement: value " + std::to_string(index) + " ('" + item + "') is not a number");
    if (!std::isfinite(*v)) throw InputError("--placement: value " + std::to_string(index) + " is not finite");
    values.push_back(*v);
  }
  const std::size_t expected = static_cast<std::size_t>(dimension) * fingers;
  if (values.size() != expected)
    throw InputError("--placement: " + std::to_string(values.size()) + " numbers given, expected " +
                     std::to_string(expected) + " (" + std::to_string(fingers) + " fingers in " +
                     std::to_string(dimension) + "D)");
  Placement p(fingers, Eigen::VectorXd(dimension));
  for (int f = 0; f < fingers; ++f)
    for (int i = 0; i < dimension; ++i) p[f](i) = values[static_cast<std::size_t>(f) * dimension + i];
  return p;
}

std::vector<Placement> read_placements(const std::string& path, int dimension, int fingers) {
  nlohmann::json j;
  try {
    // Parsing a large placements file takes seconds: poll for Ctrl-C as it goes.
    const nlohmann::json::parser_callback_t poll = [](int, nlohmann::json::parse_event_t, nlohmann::json&) {
      throw_if_cancelled();
      return true;
    };
    j = nlohmann::json::parse(read_input_file(path), poll);
  } catch (const nlohmann::json::exception& e) {  // syntax errors, and numbers that overflow a double
    throw_input_error(path, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_array()) throw_input_error(path, "expected a JSON array of placements");
  std::vector<Placement> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const auto& pj = j[k];
    const std::string where = "placement " + std::to_string(k);
    if (!pj.is_array() || pj.size() != static_cast<std::size_t>(fingers))
      throw_input_error(path, where + ": expected a list of " + std::to_string(fingers) + " finger points");
    Placement p;
    for (std::size_t f = 0; f < pj.size(); ++f) {
      const auto& xj = pj[f];
      if (!xj.is_array() || xj.size() != static_cast<std::size_t>(dimension))
        throw_input_error(path, where + ", finger " + std::to_string(f + 1) + ": expected " +
                                    std::to_string(dimension) + " coordinates");
      Eigen::VectorXd x(dimension);
      for (int i = 0; i < dimension; ++i) {
        if (!xj[i].is_number())
          throw_input_error(path, where + ", finger " + std::to_string(f + 1) + ": coordinate " +
                                      std::to_string(i + 1) + " is not a number");
        x(i) = xj[i].get<double>();
      }
      p.push_back(x);
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace caging
