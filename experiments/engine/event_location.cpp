#include "experiments/engine/event_location.hpp"

#include <cmath>

namespace biped {

namespace {

// More than the Illinois method needs from any bracket of a sample period down to 1e-12 s (it
// converges superlinearly; bisection alone would take about 30).
constexpr int kMaxTrials = 100;

}  // namespace

LocatedEvent locateEvent(PlantBackend& plant, const IntervalStart& start, double t_end, double value_start,
                         double value_end, EventWitness& witness) {
  // [a, b] brackets the root: the witness is > 0 at a, <= 0 at b (b_value: its value there);
  // fa, fb are the values the secant uses (Illinois halves the one of an end kept twice).
  double a = start.t, fa = value_start;
  double b = t_end, fb = value_end, b_value = value_end;
  int kept = 0;  // +1: a was kept by the last trial, -1: b was
  int trials = 0;
  auto integrateTo = [&](double t) {
    plant.setState(start.stance, start.q, start.qdot, start.t);
    plant.advance(start.output.tau, t);
    ++trials;
    return witness.value({t, plant.q(), plant.qdot(), start.output.tau, plant.dynamics()});
  };
  bool plant_at_b = false;
  while (!(std::abs(b_value) <= witness.tolerance()) && b - a > kEventTimeTolerance_s && trials < kMaxTrials) {
    double t = b - fb * (b - a) / (fb - fa);
    if (!(t > a && t < b)) t = 0.5 * (a + b);
    const double f = integrateTo(t);
    if (f > 0.0) {
      a = t;
      fa = f;
      if (kept == -1) fb *= 0.5;
      kept = -1;
      plant_at_b = false;
    } else {
      b = t;
      fb = b_value = f;
      if (kept == +1) fa *= 0.5;
      kept = +1;
      plant_at_b = true;
    }
  }
  if (!plant_at_b) b_value = integrateTo(b);
  return {b, b_value, trials};
}

}  // namespace biped
