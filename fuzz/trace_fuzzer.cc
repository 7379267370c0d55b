/// Fuzz target: coefficient trace files. Bytes -> the checked JSON reader -> parse_trace. A trace
/// that loads must be what the loader promises (n x n matrices with entries in [0, 1], groups of n
/// indices, noise of n finite rows of 3), a positive diagonal and no groups once
/// check_trace_duplex accepts it for a full-duplex run, and must load back from trace_document
/// to the same rounds.

#include <string>

#include "config/json_file.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "config/trace_loader.h"
#include "fuzz/fuzz_target.h"

namespace {

using otaform::core::CoefficientTrace;
using otaform::fuzz::finding;

void check_promises(const CoefficientTrace& trace) {
  if (trace.n < 1 || trace.rounds.empty()) finding("a trace with n < 1 or no rounds loaded");
  for (std::size_t k = 0; k < trace.rounds.size(); ++k) {
    const auto& xi = trace.rounds[k];
    if (xi.rows() != trace.n || xi.cols() != trace.n) {
      finding("rounds[" + std::to_string(k) + "] is not n x n");
    }
    for (int i = 0; i < trace.n; ++i) {
      for (int j = 0; j < trace.n; ++j) {
        if (!(xi(i, j) >= 0.0 && xi(i, j) <= 1.0)) {
          finding("rounds[" + std::to_string(k) + "]: a coefficient outside [0, 1] loaded");
        }
      }
    }
    const int round = static_cast<int>(k);
    if (const auto* groups = trace.groups_of(round);
        groups && groups->size() != static_cast<std::size_t>(trace.n)) {
      finding("rounds[" + std::to_string(k) + "]: groups of another size than n loaded");
    }
    if (const auto* noise = trace.noise_of(round);
        noise && (noise->rows() != trace.n || noise->cols() != 3 || !noise->allFinite())) {
      finding("rounds[" + std::to_string(k) + "]: noise not n x 3 finite values loaded");
    }
  }
  try {
    otaform::config::check_trace_duplex(trace, otaform::core::DuplexSpec(), "trace.json");
  } catch (const otaform::config::ScenarioError&) {
    return;
  }
  for (std::size_t k = 0; k < trace.rounds.size(); ++k) {
    const int round = static_cast<int>(k);
    for (int i = 0; i < trace.n; ++i) {
      if (!(trace.rounds[k](i, i) > 0.0)) {
        finding("rounds[" + std::to_string(k) + "]: diagonal <= 0 passed the full-duplex check");
      }
    }
    if (trace.groups_of(round)) finding("groups passed the full-duplex check");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace config = otaform::config;
  CoefficientTrace trace;
  try {
    const nlohmann::json doc = config::parse_json_text(otaform::fuzz::as_text(data, size),
                                                       "trace.json", config::kMaxTraceBytes);
    trace = config::parse_trace(doc, "trace.json");
  } catch (const config::ScenarioError& e) {
    otaform::fuzz::refused(e);
    return 0;
  }
  otaform::fuzz::accepted("a trace");
  check_promises(trace);
  CoefficientTrace again;
  try {
    again = config::parse_trace(config::trace_document(trace), "again.json");
  } catch (const config::ScenarioError& e) {
    finding(std::string("trace_document does not load back: ") + e.what());
  }
  if (again.n != trace.n || again.rounds.size() != trace.rounds.size()) {
    finding("trace_document loads back to another size");
  }
  for (std::size_t k = 0; k < trace.rounds.size(); ++k) {
    const int round = static_cast<int>(k);
    if (again.rounds[k] != trace.rounds[k]) {
      finding("trace_document loads back to other coefficients in round " + std::to_string(k));
    }
    const auto* groups = trace.groups_of(round);
    const auto* groups_again = again.groups_of(round);
    if ((groups == nullptr) != (groups_again == nullptr) || (groups && *groups != *groups_again)) {
      finding("trace_document loads back to other groups in round " + std::to_string(k));
    }
    const auto* noise = trace.noise_of(round);
    const auto* noise_again = again.noise_of(round);
    if ((noise == nullptr) != (noise_again == nullptr) || (noise && *noise != *noise_again)) {
      finding("trace_document loads back to other noise in round " + std::to_string(k));
    }
  }
  return 0;
}
