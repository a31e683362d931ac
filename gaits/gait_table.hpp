// A gait's reference sampled at a fixed interval: the table `biped gait --csv` writes and
// `biped.Gait.times()` gives the times of. Times min(i dt, duration) for i = 0 .. round(duration /
// dt); a table too large for its output is refused before anything is sampled or written.
#pragma once

#include "gaits/gait.hpp"

#include <string>

namespace biped::gaits {

// The largest table a request may make unless told otherwise: its CSV at most 2 GB.
inline constexpr double kDefaultMaxGaitTableBytes = 2e9;

// round(duration / dt) + 1.
long gaitTableRows(const Gait& gait, double dt_s);
// min(i dt, duration).
double gaitTableTime(const Gait& gait, double dt_s, long i);

// Refuses (std::invalid_argument) a table whose CSV could exceed `max_bytes` (0: no limit): rows
// times the widest row (every number kMaxCsvNumberBytes), naming the options that set the
// interval and the limit ("--dt", "--max-output-bytes"; Python: "dt", "max_output_bytes").
void checkGaitTableSize(const Gait& gait, double dt_s, double max_bytes, const std::string& dt_option,
                        const std::string& limit_option);

}  // namespace biped::gaits
