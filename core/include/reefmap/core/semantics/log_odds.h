#pragma once
// Log-odds helpers of the binary Bayes filter (thesis eqs. 4.8–4.10).

#include <cmath>

namespace reefmap {

// The inverse sensor model log-odds as printed in thesis §4.4 ("the log odds is 2.994").
// ln(0.95 / 0.05) is 2.944; the printed value is a digit swap. reefmap uses the correct value
// unless IsmLogOdds::kThesisPrinted asks for this one.
inline constexpr float kThesisPrintedLogOdds = 2.994f;

// l(p) = ln(p / (1 − p)).
inline float LogOdds(float p) { return std::log(p / (1.0f - p)); }

// Inverse of LogOdds: p = 1 / (1 + e^−l).
inline float ProbabilityFromLogOdds(float l) { return 1.0f / (1.0f + std::exp(-l)); }

}  // namespace reefmap
