#include "reefmap/core/navigation/multirotor_model.h"

#include <algorithm>

namespace reefmap {

Status MultirotorModelOptions::Validate() const {
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) return Status::Error("mass_kg must be > 0");
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 >= 0.0))
    return Status::Error("gravity_mps2 must be finite and >= 0");
  if (!drag_Nspm.allFinite() || (drag_Nspm.array() < 0.0).any())
    return Status::Error("drag_Nspm must be finite and >= 0");
  if (!(std::isfinite(roll_time_constant_s) && roll_time_constant_s > 0.0))
    return Status::Error("roll_time_constant_s must be > 0");
  if (!(std::isfinite(pitch_time_constant_s) && pitch_time_constant_s > 0.0))
    return Status::Error("pitch_time_constant_s must be > 0");
  if (!(std::isfinite(roll_gain) && roll_gain > 0.0)) return Status::Error("roll_gain must be > 0");
  if (!(std::isfinite(pitch_gain) && pitch_gain > 0.0))
    return Status::Error("pitch_gain must be > 0");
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
