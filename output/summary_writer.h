#pragma once
/// DIR/summary.json, rewritten (atomically) after every run so a failure loses nothing written.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::output {

class SummaryWriter {
 public:
  /// `header` holds the top-level fields ({"scenario", "seed", ...}); "runs" starts empty.
  SummaryWriter(std::filesystem::path out_dir, nlohmann::json header);

  void add_run(nlohmann::json run);
  /// Sets a top-level field and rewrites the file.
  void set(const std::string& key, nlohmann::json value);
  const nlohmann::json& document() const { return doc_; }
  std::filesystem::path path() const { return out_dir_ / "summary.json"; }

 private:
  void write() const;
  std::filesystem::path out_dir_;
  nlohmann::json doc_;
};

}  // namespace otaform::output
