// The schedule helpers every gait shares: step start times and the step containing a time.

#include "gaits/gait.hpp"

namespace biped::gaits {

double Gait::duration() const { return stepStartTime(stepCount()); }

double Gait::stepStartTime(int step) const {
  double t = 0.0;
  for (int k = 0; k < step; ++k) t += stepDuration(k);
  return t;
}

int Gait::stepAt(double t) const {
  double start = 0.0;
  const int last = stepCount() - 1;
  for (int k = 0; k < last; ++k) {
    const double end = start + stepDuration(k);
    if (t < end) return k;
    start = end;
  }
  return last;
}

GaitSample Gait::at(double t) const {
  const int k = stepAt(t);
  return sample(k, t - stepStartTime(k));
}

}  // namespace biped::gaits
