#pragma once
/// Loads each trace file once per scenario, so runs that replay the same file share it.

#include <filesystem>
#include <map>
#include <memory>

#include "config/trace_loader.h"
#include "core/scenario.h"

namespace otaform::config {

class TraceCache {
 public:
  /// The trace in `file`, loaded (and checked) on first request. Throws ScenarioError.
  std::shared_ptr<const core::CoefficientTrace> get(const std::filesystem::path& file) {
    auto& trace = traces_[file.lexically_normal()];
    if (!trace) trace = std::make_shared<const core::CoefficientTrace>(load_trace(file));
    return trace;
  }

 private:
  std::map<std::filesystem::path, std::shared_ptr<const core::CoefficientTrace>> traces_;
};

}  // namespace otaform::config
