#include "analysis/sweep_shard.h"

#include <fmt/format.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "config/json_file.h"
#include "config/limits.h"
#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "config/scenario_hash.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

using nlohmann::json;

/// The whole of `text` as an integer in [lo, hi], or nullopt.
std::optional<long long> integer(const std::string& text, long long lo, long long hi) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (*end != '\0' || errno == ERANGE || v < lo || v > hi) return std::nullopt;
  return v;
}

json spec_document(const SweepSpec& spec) {
  json axes = json::array();
  for (const SweepAxis& a : spec.axes) {
    axes.push_back({{"path", a.path},
                    {"label", a.label},
                    {"values", a.values},
                    {"scale", a.log_scale ? "log" : "linear"}});
  }
  json marks = json::array();
  for (const SweepMark& m : spec.marks) marks.push_back({{"label", m.label}, {"at", m.at}});
  return {{"name", spec.name}, {"metric", spec.metric}, {"seeds", spec.seeds},
          {"axes", axes},      {"marks", marks},        {"points", spec.points.size()}};
}

SweepSpec spec_of(const json& doc) {
  SweepSpec spec;
  spec.name = doc.at("name").get<std::string>();
  spec.metric = doc.at("metric").get<std::string>();
  spec.seeds = doc.at("seeds").get<std::vector<std::uint64_t>>();
  for (const json& a : doc.at("axes")) {
    SweepAxis axis;
    axis.path = a.at("path").get<std::string>();
    axis.label = a.at("label").get<std::string>();
    axis.values = a.at("values").get<std::vector<double>>();
    axis.log_scale = a.at("scale") == "log";
    spec.axes.push_back(std::move(axis));
  }
  for (const json& m : doc.at("marks")) {
    spec.marks.push_back({m.at("label").get<std::string>(), m.at("at").get<std::vector<double>>()});
  }
  return spec;
}

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// A row of sweep.csv as write_sweep_csv wrote it.
SweepRow row_of(const std::vector<std::string>& cells, std::size_t axes, const std::string& where) {
  const std::size_t expected = 1 + axes + 12;
  if (cells.size() != expected) {
    throw std::runtime_error(
        fmt::format("{}: {} cells, expected {}", where, cells.size(), expected));
  }
  const auto number = [&](std::size_t c) {
    char* end = nullptr;
    const double v = std::strtod(cells[c].c_str(), &end);
    if (cells[c].empty() || *end != '\0') {
      throw std::runtime_error(
          fmt::format("{}: cell {} = '{}', expected a number", where, c + 1, cells[c]));
    }
    return v;
  };
  SweepRow r;
  std::size_t c = 0;
  const auto point = integer(cells[c++], 0, config::kMaxSweepPoints);
  if (!point) throw std::runtime_error(where + ": point = '" + cells[0] + "', expected an index");
  r.point = static_cast<std::size_t>(*point);
  for (std::size_t a = 0; a < axes; ++a) r.values.push_back(number(c++));
  const auto seed = integer(cells[c++], 0, std::numeric_limits<long long>::max());
  if (!seed) throw std::runtime_error(where + ": seed = '" + cells[c - 1] + "', expected a seed");
  r.seed = static_cast<std::uint64_t>(*seed);
  r.outcome = cells[c++];
  r.decay_rate = number(c++);
  r.mse_final = number(c++);
  r.mse_floor = number(c++);
  r.mse_floor_predicted = number(c++);
  r.t_min = number(c++);
  r.t_star = number(c++);
  r.theorem1 = cells[c++] == "certified";
  r.theorem2_margin = number(c++);
  r.theorem2 = cells[c++] == "certified";
  r.error = cells[c++];
  if (!r.error.empty()) r.outcome.clear();
  return r;
}

}  // namespace

std::string parse_shard(const std::string& text, SweepShard& shard) {
  const auto refused = [&](const std::string& why) {
    return "--shard = '" + text + "', expected I/N: N parts (1.." +
           std::to_string(config::kMaxSweepPoints) +
           ") and this one, 0 <= I < N, or the environment variable that holds I "
           "(JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID)" +
           (why.empty() ? "" : ": " + why);
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) return refused("");
  const auto count = integer(text.substr(slash + 1), 1, config::kMaxSweepPoints);
  if (!count) return refused("");
  std::string index_text = text.substr(0, slash);
  if (!index_text.empty() && !std::isdigit(static_cast<unsigned char>(index_text[0]))) {
    const char* value = std::getenv(index_text.c_str());
    if (value == nullptr) return refused("$" + index_text + " is not set");
    index_text = value;
  }
  const auto index = integer(index_text, 0, *count - 1);
  if (!index) return refused("I = '" + index_text + "'");
  shard.index = static_cast<int>(*index);
  shard.count = static_cast<int>(*count);
  return "";
}

std::string sweep_digest(const SweepSpec& spec) {
  core::Scenario all;
  all.name = spec.name;
  for (const SweepPoint& p : spec.points) {
    core::RunSpec run = p.run;
    run.slug = std::to_string(p.index);
    run.label = json(p.values).dump();
    run.seed = p.seed;
    all.runs.push_back(std::move(run));
  }
  json doc = spec_document(spec);
  doc["runs"] = config::scenario_hash(all);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx",
                static_cast<unsigned long long>(config::fnv1a64(doc.dump())));
  return text;
}

void write_shard_record(const std::filesystem::path& out, const SweepSpec& spec,
                        const SweepShard& shard) {
  std::filesystem::create_directories(out);
  const json record = {{"shard", shard.index},
                       {"shards", shard.count},
                       {"digest", sweep_digest(spec)},
                       {"sweep", spec_document(spec)}};
  output::write_file_atomically(out / "shard.json", record.dump(2) + "\n");
}

MergedSweep merge_sweep_shards(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw std::runtime_error("no shard directories to merge");
  MergedSweep merged;
  std::string digest;
  int shards = 0;
  std::size_t points = 0;
  std::map<int, std::filesystem::path> seen;
  std::map<std::size_t, SweepRow> rows;
  for (const std::filesystem::path& dir : dirs) {
    const std::string where = (dir / "shard.json").string();
    json record;
    try {
      record = config::read_json_file(dir / "shard.json");
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string(e.what()) + " (a directory of `otaform sweep --shard`)");
    }
    try {
      const int index = record.at("shard").get<int>();
      const int count = record.at("shards").get<int>();
      if (digest.empty()) {
        digest = record.at("digest").get<std::string>();
        shards = count;
        merged.spec = spec_of(record.at("sweep"));
        points = record.at("sweep").at("points").get<std::size_t>();
      } else if (record.at("digest") != digest || count != shards) {
        throw std::runtime_error(
            fmt::format("shard {}/{} of sweep {}, expected a shard of {} parts of sweep {} (as {})",
                        index, count, record.at("digest").get<std::string>(), shards, digest,
                        seen.begin()->second.string()));
      }
      if (index < 0 || index >= count) {
        throw std::runtime_error(fmt::format("shard = {}, expected 0..{}", index, count - 1));
      }
      if (const auto [it, fresh] = seen.emplace(index, dir); !fresh) {
        throw std::runtime_error(
            fmt::format("shard {}/{} again (it is {} too)", index, count, it->second.string()));
      }
      const SweepShard shard{index, count};
      const std::string csv =
          config::read_regular_file(dir / "sweep.csv", config::kMaxScenarioBytes * 16);
      std::istringstream lines(csv);
      std::string line;
      std::getline(lines, line);  // the header
      for (int n = 2; std::getline(lines, line); ++n) {
        const std::string at = fmt::format("{}:{}", (dir / "sweep.csv").string(), n);
        SweepRow row = row_of(cells_of(line), merged.spec.axes.size(), at);
        if (!shard.has(row.point) || row.point >= points) {
          throw std::runtime_error(fmt::format("{}: point {}, expected a point of shard {}/{}", at,
                                               row.point, index, count));
        }
        if (!rows.emplace(row.point, std::move(row)).second) {
          throw std::runtime_error(fmt::format("{}: point {} twice", at, row.point));
        }
      }
    } catch (const json::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    } catch (const config::ScenarioError& e) {
      throw std::runtime_error(e.what());
    }
  }
  for (int i = 0; i < shards; ++i) {
    if (seen.count(i) == 0) {
      throw std::runtime_error(fmt::format("shard {}/{} of sweep {} is missing (merged: {} of {})",
                                           i, shards, digest, seen.size(), shards));
    }
  }
  if (rows.size() != points) {
    throw std::runtime_error(fmt::format(
        "{} of the sweep's {} points have rows (a shard ended early?)", rows.size(), points));
  }
  for (auto& [index, row] : rows) merged.result.rows.push_back(std::move(row));
  return merged;
}

}  // namespace otaform::analysis
