#include "reefmap/core/navigation/multirotor_model.h"

#include <algorithm>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status MultirotorModelOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(mass_kg, "mass_kg"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(gravity_mps2, "gravity_mps2"));
  if (!drag_Nspm.allFinite() || (drag_Nspm.array() < 0.0).any())
    return Status::Error("drag_Nspm must be finite and >= 0");
  REEFMAP_RETURN_IF_ERROR(Positive(roll_time_constant_s, "roll_time_constant_s"));
  REEFMAP_RETURN_IF_ERROR(Positive(pitch_time_constant_s, "pitch_time_constant_s"));
  REEFMAP_RETURN_IF_ERROR(Positive(roll_gain, "roll_gain"));
  REEFMAP_RETURN_IF_ERROR(Positive(pitch_gain, "pitch_gain"));
  return Status::Ok();
}

MultirotorState SimulateMultirotor(const MultirotorModelOptions& o, const MultirotorState& x,
                                   const MultirotorInput& u, double dt, double max_substep_s) {
  const int steps = std::max(1, static_cast<int>(std::ceil(dt / max_substep_s - 1e-9)));
  const double h = dt / steps;
  MultirotorState state = x, next;
  for (int i = 0; i < steps; ++i) {
    MultirotorRk4Step(o, state.data(), u.data(), h, next.data());
    state = next;
  }
  return state;
}

}  // namespace reefmap
