#include "orchestrator/traffic_ledger.h"

#include <algorithm>

namespace otaform::orchestrator {

nlohmann::json TrafficLedger::run(const std::map<std::string, nlohmann::json>& totals) {
  nlohmann::json by_topic = nlohmann::json::object();
  std::uint64_t samples = 0, bytes = 0;
  for (const auto& [name, traffic] : totals) {
    const auto it = last_.find(name);
    const nlohmann::json before = it != last_.end() ? it->second : nlohmann::json::object();
    for (const auto& [topic, t] : traffic.items()) {
      const auto since = [&](const char* field) {
        const auto total = t[field].get<std::uint64_t>();
        const auto earlier =
            before.value(topic, nlohmann::json::object()).value(field, std::uint64_t{0});
        return total >= earlier ? total - earlier : total;
      };
      const std::uint64_t s = since("samples");
      const std::uint64_t b = since("bytes");
      auto& slot = by_topic[topic];
      if (slot.is_null()) slot = {{"samples", 0}, {"bytes", 0}};
      slot["samples"] = slot.value("samples", std::uint64_t{0}) + s;
      slot["bytes"] = slot.value("bytes", std::uint64_t{0}) + b;
      samples += s;
      bytes += b;
    }
    last_[name] = traffic;
  }
  return {{"by_topic", by_topic}, {"samples", samples}, {"bytes", bytes}};
}

std::optional<nlohmann::json> run_done_traffic(const idl::StatusMsg& status, std::uint32_t run) {
  if (status.state != "run-done") return std::nullopt;
  const auto detail = nlohmann::json::parse(status.detail, nullptr, false);
  if (!detail.is_object() || detail.value("run", -1) != static_cast<long long>(run)) {
    return std::nullopt;
  }
  return detail.value("traffic", nlohmann::json());
}

std::vector<std::string> reporting(const std::vector<std::string>& expected,
                                   const std::vector<std::string>& gone) {
  std::vector<std::string> names;
  for (const std::string& name : expected) {
    if (std::find(gone.begin(), gone.end(), name) == gone.end()) names.push_back(name);
  }
  return names;
}

}  // namespace otaform::orchestrator
