#include "analysis/run_theory.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "analysis/statistics.h"
#include "core/dynamics_factory.h"
#include "core/stochastic.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

/// JSON has no infinity: non-finite numbers are written as null.
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

/// Bytes of the parameters: equal specs give equal keys (padding can only cost a second fit).
std::string spec_key(const core::DynamicsSpec& spec) {
  return std::visit(
      [&](const auto& p) {
        std::string key = std::to_string(spec.index());
        const auto* bytes = reinterpret_cast<const unsigned char*>(&p);
        for (std::size_t b = 0; b < sizeof(p); ++b) key += fmt::format("{:02x}", bytes[b]);
        return key;
      },
      spec);
}

}  // namespace

std::string status_word(bool certified) { return certified ? "certified" : "not certified"; }

std::vector<AgentTracking> tracking_constants(const core::RunSpec& run) {
  std::vector<AgentTracking> out;
  std::map<std::string, AgentTracking> fitted;  // estimating is costly; specs repeat
  for (const core::AgentSpec& agent : run.agents) {
    const auto system = core::make_tracking_system(agent.dynamics);
    if (auto bound = system->bound()) {
      out.push_back({*bound, std::nullopt});
      continue;
    }
    const std::string key = spec_key(agent.dynamics);
    auto it = fitted.find(key);
    if (it == fitted.end()) {
      const core::TrackingFit fit = core::estimate_tracking_bound(*system);
      it = fitted.emplace(key, AgentTracking{fit.bound, fit}).first;
    }
    out.push_back(it->second);
  }
  return out;
}

RunTheory compute_run_theory(const core::RunSpec& run, const RunData& data,
                             const TheoryOptions& options) {
  RunTheory t;
  t.tracking = tracking_constants(run);
  t.has_weights = data.has_weights;
  if (data.has_weights) {
    t.curve = core::mixing_curve(data.weights, options.max_window);
    if (!t.curve.empty()) {
      t.tau1_rounds = t.curve.front().tau1;  // tau_1(H_k): the windows of length 1
    } else {
      for (const auto& h : data.weights) t.tau1_rounds.push_back(core::tau1(h));
    }
  }
  std::vector<core::TrackingBound> bounds;
  for (const auto& a : t.tracking) bounds.push_back(a.bound);
  if (bounds.empty()) throw std::invalid_argument("run " + run.slug + " has no agents");
  t.theorem1 = core::theorem1(bounds, t.curve, run.timing.T_min);
  t.theorem2 = core::theorem2(data.realised, t.curve, options.sigma_grid);
  if (data.has_weights && t.theorem2.window > 0) {
    // The curve computed every start of Theorem 2's window already.
    const auto w = static_cast<std::size_t>(t.theorem2.window);
    t.tau1_window = w <= t.curve.size() ? t.curve[w - 1].tau1
                                        : core::window_tau1(data.weights, t.theorem2.window);
  }
  return t;
}

nlohmann::json theory_json(const RunTheory& t, const core::RunSpec& run) {
  nlohmann::json agents = nlohmann::json::array();
  for (std::size_t i = 0; i < t.tracking.size(); ++i) {
    const AgentTracking& a = t.tracking[i];
    nlohmann::json j = {
        {"agent", run.agents[i].id}, {"C", num(a.bound.C)}, {"lambda", num(a.bound.lambda)}};
    if (a.fit) {
      j["source"] = "step_response_fit";
      j["fit"] = {{"r_squared", a.fit->r_squared},
                  {"responses", a.fit->responses},
                  {"samples", a.fit->samples},
                  {"duration_s", a.fit->duration}};
    } else {
      j["source"] = "closed_form";
    }
    agents.push_back(std::move(j));
  }
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& w : t.curve) {
    curve.push_back({{"L", w.window},
                     {"tau1_worst", w.tau1_worst},
                     {"mu", w.mu},
                     {"worst_start", w.worst_start},
                     {"T_star", num(core::theorem1_period(t.theorem1.c_max, t.theorem1.lambda_min,
                                                          w.window, w.mu))}});
  }
  const auto& t1 = t.theorem1;
  const auto& t2 = t.theorem2;
  nlohmann::json theorem1 = {{"status", status_word(t1.certified)},
                             {"L", t1.window},
                             {"mu", t1.mu},
                             {"C_max", num(t1.c_max)},
                             {"lambda_min", t1.lambda_min},
                             {"T_star", num(t1.t_star)},
                             {"T_min", t1.t_min}};
  if (!t.has_weights) {
    theorem1["reason"] = "no weights.csv: the realised H_k are unknown";
  } else if (!std::isfinite(t1.t_star)) {
    theorem1["reason"] = fmt::format("no window of length <= {} mixes (mu = 0)", t.curve.size());
  } else {
    theorem1["reason"] =
        fmt::format("T_min = {:g} {} T* = {:.4g}", t1.t_min, t1.certified ? ">" : "<=", t1.t_star);
  }
  nlohmann::json theorem2 = {
      {"status", status_word(t2.certified)},
      {"L", t2.window},
      {"mu", t2.mu},
      {"sigma_min", t2.sigma_min},
      {"bound", t2.bound},
      {"min_margin", num(t2.min_margin)},
      {"median_margin", num(median(t2.margin))},
      {"max_sigma_beta", num(t2.worst_delta.empty() ? 0.0
                                                    : *std::max_element(t2.worst_delta.begin(),
                                                                        t2.worst_delta.end()))},
      {"median_sigma_beta", num(median(t2.worst_delta))},
      {"rounds_holding", t2.rounds_holding},
      {"rounds", t2.margin.size()},
      {"agent_max_sigma_beta", nlohmann::json::array()}};
  for (double d : t2.agent_worst) theorem2["agent_max_sigma_beta"].push_back(num(d));
  double tau_max = 0.0, tau_sum = 0.0;
  for (double v : t.tau1_rounds) tau_max = std::max(tau_max, v), tau_sum += v;
  return {
      {"meaning",
       "certified: the paper's sufficient condition holds for this realised run, so the formation "
       "is reached; not certified: the condition fails, which says nothing either way (see "
       "outcome)"},
      {"tracking", {{"agents", agents}, {"C_max", num(t1.c_max)}, {"lambda_min", t1.lambda_min}}},
      {"mixing",
       {{"curve", curve},
        {"tau1_rounds",
         {{"max", t.tau1_rounds.empty() ? nlohmann::json() : nlohmann::json(tau_max)},
          {"mean", t.tau1_rounds.empty() ? nlohmann::json()
                                         : nlohmann::json(tau_sum / t.tau1_rounds.size())}}},
        {"best", {{"L", t1.window}, {"mu", t1.mu}, {"for", "smallest Theorem 1 T*"}}}}},
      {"theorem1", theorem1},
      {"theorem2", theorem2},
  };
}

void write_theory_tables(const std::filesystem::path& run_dir, const RunTheory& t,
                         const RunData& data) {
  const auto write = [](const std::filesystem::path& path, const std::string& text) {
    output::write_file(path, text);
  };
  std::string rows = "k,t,tau1,tau1_window,sigma_beta,worst_agent,bound,margin\n";
  for (std::size_t k = 0; k < t.theorem2.margin.size(); ++k) {
    const double tau = k < t.tau1_rounds.size() ? t.tau1_rounds[k] : std::nan("");
    const double win = k < t.tau1_window.size() ? t.tau1_window[k] : std::nan("");
    rows += fmt::format("{},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g}\n", k, data.times[k],
                        tau, win, t.theorem2.worst_delta[k], t.theorem2.worst_agent[k],
                        t.theorem2.bound, t.theorem2.margin[k]);
  }
  write(run_dir / "theory.csv", rows);
  std::string mixing = "L,tau1_worst,mu,T_star\n";
  for (const auto& w : t.curve) {
    mixing +=
        fmt::format("{},{:.17g},{:.17g},{:.17g}\n", w.window, w.tau1_worst, w.mu,
                    core::theorem1_period(t.theorem1.c_max, t.theorem1.lambda_min, w.window, w.mu));
  }
  write(run_dir / "mixing.csv", mixing);
}

}  // namespace otaform::analysis
