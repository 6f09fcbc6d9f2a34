#pragma once
// Physics validation of a hole cage (issue 16): a finger inside a hole of a
// 2D object cages it at every dispersion, whatever the other fingers do, so
// the protocol runs that finger alone (the others cannot change the verdict).
//
// Per trial (its seed from the base seed and the trial number, as for the
// other protocols): the object is the extruded prism with its holes (the
// convex pieces of its solid), under the same gravity, tumbling and random
// forces as the two-finger protocol (TrialPlan); one sphere finger of radius
// r starts at the hole cage's representative point and moves kinematically,
// first through random keys (every 0.5 s, each within 0.5 L of the start,
// smoothstep between them) for half the trial, then pushing at L per second
// in a direction that turns smoothly to a new random one every 0.25 s; it
// yields as the two-finger protocol's fingers do (the path's clock holds
// while it is pressed deeper than 0.3 r into the object). The finger is followed in
// the object's frame after every step: TrialResult::max_hole_exit is the
// largest signed distance of its centre from the hole's free region (< 0:
// inside at every step). A trial within the cage escapes when the finger
// leaves the hole or the object's centroid gets farther than L + r from it
// (then the object's circumscribed disc clears the finger); it must never.
//
// The exceeded control (ProtocolOptions::exceed): the same motions with the
// finger started just outside the outline (the outline's point nearest the
// hole's representative, pushed out to 1.1 r); it escapes when the centroid
// gets farther than L + r from the finger (the finger left the ring's
// footprint), which should happen in most trials.
//
// Finger radius: options.finger_radius, else min(0.02 L, clearance / 2.2);
// a hole whose clearance leaves room for no finger of kMinFingerRadius L
// (clearance <= 1.1 r) is untestable (UntestableCage with the numbers).
// Independence: takes the object and the hole cage (geometry/holes.h), never
// the roadmaps.
#include <memory>

#include "caging/geometry/holes.h"
#include "caging/geometry/object.h"
#include "caging/validation/validation.h"

namespace caging::validation {

class HoleValidation {
 public:
  /// Throws std::invalid_argument for a 3D object or a hole the object does
  /// not have, UntestableCage when no finger fits the hole.
  HoleValidation(const Object& object, const HoleCage& cage, const ProtocolOptions& options);
  ~HoleValidation();
  HoleValidation(const HoleValidation&) = delete;
  HoleValidation& operator=(const HoleValidation&) = delete;

  [[nodiscard]] const ProtocolSetup& setup() const;
  [[nodiscard]] const ProtocolOptions& options() const;
  /// One trial (seed trial_seed(options.seed, trial)).
  [[nodiscard]] TrialResult run_trial(Engine engine, int trial) const;
  /// options.trials trials.
  [[nodiscard]] EngineResult run(Engine engine) const;

 private:
  void prepare(Engine engine) const;  ///< builds the engine's model on first use
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caging::validation
