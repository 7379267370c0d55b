#include "output/output_directory.h"

#include <fcntl.h>
#include <unistd.h>

#include <exception>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace otaform::output {

nlohmann::json incomplete_run(nlohmann::json run, int last_instant) {
  run["status"] = "incomplete";
  run["last_instant"] = last_instant;
  return run;
}

std::filesystem::path reserve_path(const std::filesystem::path& dir) {
  return dir / ".otaform.reserve";
}

void release_reserve(const std::filesystem::path& dir) {
  std::error_code ignored;  // none, or a directory that is gone: nothing to give back
  std::filesystem::remove(reserve_path(dir), ignored);
}

OutputDirectory::OutputDirectory(std::filesystem::path dir, const core::Scenario& scenario,
                                 std::string mode)
    : dir_(std::move(dir)),
      summary_(dir_, {{"scenario", scenario.name},
                      {"seed", scenario.seed},
                      {"scenario_hash", scenario.hash},
                      {"mode", std::move(mode)},
                      {"status", "running"}}) {
  keep_reserve();
}

OutputDirectory::~OutputDirectory() { release_reserve(dir_); }

void OutputDirectory::keep_reserve() {
  // What recording a failure writes: summary.json (a little longer: the run that broke off, the
  // failure) and DIR/scenario.json, each beside the file it replaces (write_file_atomically).
  constexpr std::uintmax_t kSlack = 64 * 1024;
  std::uintmax_t need = kSlack;
  for (const char* name : {"summary.json", "scenario.json"}) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(dir_ / name, ec);
    if (!ec) need += size;
  }
  const int fd = ::open(reserve_path(dir_).c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return;  // best effort: the run does not depend on it
  // Blocks allocated, not a sparse file (it only grows: a larger reserve stays). A disk too full
  // for it fails the run's own writes soon, with their own message.
  if (::posix_fallocate(fd, 0, static_cast<off_t>(need)) != 0) {
    // as above: whatever it holds already stays the reserve
  }
  ::close(fd);
}

RunRecorder& OutputDirectory::begin_run(const core::RunSpec& run) {
  keep_reserve();  // DIR/scenario.json is written by now
  current_ = std::make_unique<RunRecorder>(dir_, run, mcap_, live_);
  plotted_.push_back({run.label, run.slug});
  specs_.push_back(run);
  return *current_;
}

nlohmann::json OutputDirectory::end_run(const nlohmann::json& extra) {
  if (!current_) throw std::logic_error("OutputDirectory::end_run without begin_run");
  current_->close();  // checked: the run's rows are on disk before its summary says so
  nlohmann::json run = current_->summary(extra);
  run["status"] = "complete";
  current_.reset();
  summary_.add_run(run);
  keep_reserve();  // summary.json has grown
  return run;
}

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

nlohmann::json side(const nlohmann::json& run) {
  nlohmann::json s = {{"slug", run["slug"]}, {"transmissions", run["transmissions"]}};
  if (run.contains("dds_traffic")) {
    s["dds_samples"] = run["dds_traffic"]["samples"];
    s["dds_bytes"] = run["dds_traffic"]["bytes"];
  }
  return s;
}

}  // namespace

std::string OutputDirectory::finish(bool plots) {
  const nlohmann::json& runs = summary_.document()["runs"];
  nlohmann::json comparisons = nlohmann::json::array();
  for (std::size_t a = 0; a < specs_.size() && a < runs.size(); ++a) {
    if (specs_[a].channel.protocol != core::Protocol::kOverTheAir) continue;
    for (std::size_t b = 0; b < specs_.size() && b < runs.size(); ++b) {
      if (specs_[b].channel.protocol != core::Protocol::kNodeToNode) continue;
      if (!core::same_system(specs_[a], specs_[b])) continue;
      const nlohmann::json ota = side(runs[a]);
      const nlohmann::json n2n = side(runs[b]);
      nlohmann::json c = {
          {"ota", ota},
          {"node_to_node", n2n},
          {"trajectories_identical", slurp(dir_ / specs_[a].slug / "agents.csv") ==
                                         slurp(dir_ / specs_[b].slug / "agents.csv")},
          {"transmission_ratio", runs[b]["transmissions"]["node_to_node"].get<double>() /
                                     runs[a]["transmissions"]["ota"].get<double>()},
      };
      if (ota.contains("dds_bytes")) {
        c["dds_bytes_ratio"] = n2n["dds_bytes"].get<double>() / ota["dds_bytes"].get<double>();
      }
      comparisons.push_back(std::move(c));
    }
  }
  if (!comparisons.empty()) summary_.set("protocol_comparison", comparisons);
  summary_.set("status", "complete");
  return plots ? plot_all(dir_, plotted_) : std::string();
}

void OutputDirectory::fail(const std::string& status, nlohmann::json failure) {
  release_reserve(dir_);  // first: the disk may be full
  std::exception_ptr unclosed;
  if (current_) {
    nlohmann::json run = incomplete_run(current_->summary(), current_->last_instant());
    failure["run"] = run["slug"];
    failure["last_instant"] = run["last_instant"];
    try {
      current_->close();  // the CSVs end at last_instant whatever happens (RunRecorder::record)
    } catch (const WriteError&) {
      unclosed = std::current_exception();  // e.g. the MCAP's footer: told after the record
    }
    current_.reset();
    summary_.add_run(std::move(run));
  }
  summary_.set("failure", std::move(failure));
  summary_.set("status", status);
  if (unclosed) std::rethrow_exception(unclosed);
}

}  // namespace otaform::output
