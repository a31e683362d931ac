#include "gaits/gait_table.hpp"

#include "biped/support/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace biped::gaits {

long gaitTableRows(const Gait& gait, double dt_s) { return std::lround(gait.duration() / dt_s) + 1; }

double gaitTableTime(const Gait& gait, double dt_s, long i) { return std::min(i * dt_s, gait.duration()); }

void checkGaitTableSize(const Gait& gait, double dt_s, double max_bytes, const std::string& dt_option,
                        const std::string& limit_option) {
  if (max_bytes <= 0) return;
  const int n = static_cast<int>(gait.sample(0, 0.0).q_d.size());
  const double rows = std::floor(gait.duration() / dt_s + 0.5) + 1.0;
  const double row_bytes = kMaxCsvNumberBytes * (3 * n + 5) + 8.0;  // t, step, stance, 3n joint values, 4 Cartesian
  const double bytes = rows * row_bytes;
  if (bytes > max_bytes)
    throw std::invalid_argument("the table would have " + shortestText(rows) + " rows (duration " +
                             shortestText(gait.duration()) + " s / " + dt_option + " " + shortestText(dt_s) +
                             " s), up to " + shortestText(std::ceil(bytes / 1e6)) + " MB as CSV, above " + limit_option +
                             " = " + shortestText(max_bytes) + " bytes; raise " + dt_option +
                             ", shorten the gait, or raise " + limit_option + " (0: no limit)");
}

}  // namespace biped::gaits
