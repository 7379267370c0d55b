#include "core/outcome.h"

#include <cmath>
#include <limits>

namespace otaform::core {

Outcome classify_outcome(const std::vector<double>& times, const std::vector<double>& mse,
                         const OutcomeRule& rule) {
  if (mse.empty()) return Outcome::kUndecided;
  const double first = mse.front();
  const double last = mse.back();
  if (!std::isfinite(last)) return Outcome::kDiverging;
  // Formed first: a run that starts and stays at MSE 0 (e.g. one agent) has no trend to fit.
  if (last <= rule.absolute_floor) return Outcome::kConverging;
  const double rate = decay_rate(times, mse);
  if (!std::isfinite(rate)) return Outcome::kUndecided;
  if (rate >= rule.min_rate && last > first) return Outcome::kDiverging;
  if (rate <= -rule.min_rate && last < first) return Outcome::kConverging;
  return Outcome::kUndecided;
}

std::string_view outcome_name(Outcome outcome) {
  switch (outcome) {
    case Outcome::kConverging:
      return "converging";
    case Outcome::kDiverging:
      return "diverging";
    case Outcome::kUndecided:
      break;
  }
  return "undecided";
}

double decay_rate(const std::vector<double>& times, const std::vector<double>& mse) {
  double st = 0, sy = 0, stt = 0, sty = 0;
  int m = 0;
  for (std::size_t k = mse.size() / 2; k < mse.size() && k < times.size(); ++k) {
    if (!(mse[k] > 0.0) || !std::isfinite(mse[k])) continue;
    const double y = std::log(mse[k]);
    st += times[k];
    sy += y;
    stt += times[k] * times[k];
    sty += times[k] * y;
    ++m;
  }
  const double denom = m * stt - st * st;
  if (m < 2 || denom == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (m * sty - st * sy) / denom;
}

}  // namespace otaform::core
