#pragma once
// Classical fourth-order Runge–Kutta step for ẋ = f(x) with the inputs held constant over the
// step (zero-order hold), as the vehicle models use it.

namespace reefmap {

// State must support x + dt·k and scalar multiplication (Eigen vectors do).
template <class State, class Derivative>
State Rk4Step(const State& x, double dt, const Derivative& f) {
  const State k1 = f(x);
  const State k2 = f(State(x + 0.5 * dt * k1));
  const State k3 = f(State(x + 0.5 * dt * k2));
  const State k4 = f(State(x + dt * k3));
  return State(x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
}

}  // namespace reefmap
