#pragma once
// The engine a roadmap class (TwoFingerCaging, NFingerCaging) keeps: one for
// the object's dimension.
#include <memory>
#include <type_traits>

namespace caging::internal {

template <template <int> class Engine>
struct EngineByDimension {
  std::unique_ptr<Engine<2>> e2;
  std::unique_ptr<Engine<3>> e3;

  /// Builds the engine of `dimension` (2, else 3): make(std::integral_constant<int, D>{}).
  template <class Make>
  void make(int dimension, Make&& make_engine) {
    if (dimension == 2) e2 = make_engine(std::integral_constant<int, 2>{});
    else e3 = make_engine(std::integral_constant<int, 3>{});
  }

  /// visit(engine) on the engine built.
  template <class Visit>
  decltype(auto) visit(Visit&& visit_engine) const {
    return e2 ? visit_engine(*e2) : visit_engine(*e3);
  }
};

}  // namespace caging::internal
