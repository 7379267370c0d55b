#include "output/run_recorder.h"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>

#include "core/outcome.h"
#include "core/stochastic.h"

namespace otaform::output {
namespace {

/// Linear-interpolated percentile q in [0, 100].
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

nlohmann::json timing_json(const core::TimingSpec& t) {
  if (t.fixed()) return t.T_min;
  return {{"min", t.T_min}, {"max", t.T_max}};
}

}  // namespace

nlohmann::json percentiles_json(const std::vector<double>& samples) {
  if (samples.empty()) return {{"samples", 0}};
  return {{"p50", percentile(samples, 50)},
          {"p90", percentile(samples, 90)},
          {"p99", percentile(samples, 99)},
          {"max", percentile(samples, 100)},
          {"samples", samples.size()}};
}

std::string protocol_name(core::Protocol protocol) {
  return protocol == core::Protocol::kNodeToNode ? "node_to_node" : "ota";
}

void RunTally::add_instant(double t, double mse_k, double latency_ms) {
  times.push_back(t);
  mse.push_back(mse_k);
  if (latency_ms >= 0.0) latencies_ms.push_back(latency_ms);
}

void RunTally::add_round(const core::TransmissionCount& round, const InstantRecord& counts) {
  total += round;
  ++rounds;
  links += counts.active_links;
  hull_excess_max = std::max(hull_excess_max, counts.hull_excess);
  channel_events += counts.channel_events;
  late += counts.late;
  held += counts.held;
  clipped += counts.clipped;
  unnormalized += counts.unnormalized;
}

void RunTally::add_agents(const std::vector<AgentSample>& agents) {
  const std::size_t n = std::max(agents.size(), slots_missed.size());
  for (auto* v : {&slots_missed, &references_held, &clipped_slots, &unnormalized_receptions}) {
    v->resize(n, 0);
  }
  for (std::size_t i = 0; i < agents.size(); ++i) {
    slots_missed[i] += agents[i].late ? 1 : 0;
    references_held[i] += agents[i].held ? 1 : 0;
    clipped_slots[i] += agents[i].clipped;
    unnormalized_receptions[i] += agents[i].unnormalized ? 1 : 0;
  }
}

nlohmann::json run_summary(const core::RunSpec& run, const RunTally& tally,
                           const nlohmann::json& extra) {
  const core::Outcome outcome = core::classify_outcome(tally.times, tally.mse);
  nlohmann::json j = {
      {"label", run.label},
      {"slug", run.slug},
      {"seed", run.seed},
      {"n_agents", run.agents.size()},
      {"rounds", tally.rounds},
      {"T", timing_json(run.timing)},
      {"horizon", tally.times.empty() ? 0.0 : tally.times.back()},
      {"protocol", protocol_name(run.channel.protocol)},
      {"mse_initial", tally.mse.empty() ? 0.0 : tally.mse.front()},
      {"mse_final", tally.mse.empty() ? 0.0 : tally.mse.back()},
      {"decay_rate", core::decay_rate(tally.times, tally.mse)},
      {"outcome", std::string(core::outcome_name(outcome))},
      {"active_links", tally.links},
      {"transmissions", {{"ota", tally.total.ota}, {"node_to_node", tally.total.node_to_node}}},
      {"hull_excess_max", tally.hull_excess_max},
      {"channel_events", tally.channel_events},
      {"late_broadcasts", tally.late},
      {"held_references", tally.held},
      {"deadline_miss_rate",
       tally.rounds == 0 || run.agents.empty()
           ? 0.0
           : static_cast<double>(tally.late) /
                 (static_cast<double>(tally.rounds) * static_cast<double>(run.agents.size()))},
  };
  j["unnormalized_receptions"] = tally.unnormalized;
  const bool radio = run.channel.radio.has_value();
  if (radio) j["clipped_transmissions"] = tally.clipped;
  if (run.channel.duplex.half()) j["duplex_groups"] = run.channel.duplex.groups;
  const bool per_agent_counts = tally.late > 0 || tally.held > 0 || radio || tally.unnormalized > 0;
  if (per_agent_counts && !tally.slots_missed.empty()) {
    nlohmann::json per_agent = nlohmann::json::array();
    for (std::size_t i = 0; i < tally.slots_missed.size(); ++i) {
      nlohmann::json a = {{"agent", i},
                          {"slots_missed", tally.slots_missed[i]},
                          {"references_held", tally.references_held[i]},
                          {"unnormalized", tally.unnormalized_receptions[i]}};
      if (radio) a["clipped"] = tally.clipped_slots[i];
      per_agent.push_back(a);
    }
    j["agents"] = per_agent;
  }
  if (!tally.latencies_ms.empty()) j["round_latency_ms"] = percentiles_json(tally.latencies_ms);
  j.update(extra);
  return j;
}

RunRecorder::RunRecorder(const std::filesystem::path& out_dir, const core::RunSpec& run, bool mcap,
                         TopicSink* live)
    : run_(run), dir_(out_dir / run.slug), topics_(run.agents.size()), live_(live) {
  std::filesystem::create_directories(dir_);
  rounds_ = std::make_unique<OutputFile>(dir_ / "rounds.csv");
  agents_ = std::make_unique<OutputFile>(dir_ / "agents.csv");
  weights_ = std::make_unique<OutputFile>(dir_ / "weights.csv");
  rounds_->write(
      "k,t,mse,disagreement,tau1,active_links,ota_transmissions,node_to_node_transmissions,"
      "ota_cumulative,node_to_node_cumulative,hull_excess,channel_events,transmitters,late,held,"
      "clipped,unnormalized,latency_ms\n");
  agents_->write("k,t,agent,x,y,heading,ref_x,ref_y,shifted_x,shifted_y\n");
  weights_->write("k,i,j,h\n");
  // The headers are whole: a failure of the first instant keeps them.
  rounds_->commit();
  agents_->commit();
  weights_->commit();
  if (mcap) {
    mcap_ = std::make_unique<RunMcap>(out_dir / (run.slug + ".mcap"), topics_);
    mcap_->flush();
  }
  if (live_) live_->begin_run(run.slug, topics_);
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::close() {
  rounds_->close();
  agents_->close();
  weights_->close();
  if (mcap_) mcap_->close();
}

namespace {

/// x as {:.17g} writes it (printf's %.17g: both are specified so), by std::to_chars, which is
/// a third faster: an instant of 10^5 agents has 2.4 10^6 weights.
void append_g17(fmt::memory_buffer& out, double x) {
  char digits[32];
  const auto end = std::to_chars(digits, digits + sizeof digits, x, std::chars_format::general, 17);
  out.append(digits, end.ptr);
}

/// Rows first..last of a table, each appended by `row(buffer, i)`.
template <class Row>
void append_rows(fmt::memory_buffer& out, std::size_t first, std::size_t last, const Row& row) {
  out.clear();  // its capacity stays
  for (std::size_t i = first; i < last; ++i) row(out, i);
}

/// Rows 0..n-1 into `text`: in two halves on two threads when there are at least
/// `parallel_from` of them (a large swarm's instant: 10^5 agent rows, 2.4 10^6 weights), one
/// after the other, so the text is the same either way.
template <class Row>
void format_rows(std::size_t n, std::size_t parallel_from, const Row& row, TextParts& text) {
  if (n < parallel_from || std::thread::hardware_concurrency() < 2) {
    append_rows(text.head, 0, n, row);
    text.tail.clear();
    return;
  }
  std::thread second([&text, n, &row] { append_rows(text.tail, n / 2, n, row); });
  append_rows(text.head, 0, n / 2, row);
  second.join();
}

void write_parts(OutputFile& file, const TextParts& text) {
  file.write(std::string_view(text.head.data(), text.head.size()));
  file.write(std::string_view(text.tail.data(), text.tail.size()));
}

/// Rows (agents, or H_k's receivers) from which an instant is formatted on two threads.
constexpr std::size_t kParallelRows = 4096;

}  // namespace

std::string TextParts::str() const {
  std::string text(head.data(), head.size());
  text.append(tail.data(), tail.size());
  return text;
}

InstantText format_instant(const InstantRecord& in, const std::vector<core::Vec2>& shifted,
                           const RoundFigures& figures) {
  InstantText text;
  format_instant(in, shifted, figures, text);
  return text;
}

void format_instant(const InstantRecord& in, const std::vector<core::Vec2>& shifted,
                    const RoundFigures& figures, InstantText& text) {
  const bool is_round = in.weights.size() != 0;
  const std::string tau = is_round ? fmt::format("{:.17g}", core::tau1(in.weights)) : "nan";
  const std::string hull = is_round ? fmt::format("{:.17g}", in.hull_excess) : "nan";
  const std::string latency = in.latency_ms >= 0.0 ? fmt::format("{:.6f}", in.latency_ms) : "";
  const auto count = [is_round](int c) { return is_round ? std::to_string(c) : std::string(); };
  format_rows(
      in.agents.size(), kParallelRows,
      [&in, &shifted](fmt::memory_buffer& out, std::size_t i) {
        const AgentSample& a = in.agents[i];
        fmt::format_to(fmt::appender(out),
                       FMT_COMPILE("{},{:.17g},{},{:.17g},{:.17g},{:.17g},{:."
                                   "17g},{:.17g},{:.17g},{:.17g}\n"),
                       in.k, in.t, i, a.position.x(), a.position.y(), a.heading, a.reference.x(),
                       a.reference.y(), shifted[i].x(), shifted[i].y());
      },
      text.agents);
  // h_ij,k of receiver i from transmitter j, nonzero entries only.
  format_rows(
      static_cast<std::size_t>(in.weights.rows()), kParallelRows,
      [&in](fmt::memory_buffer& out, std::size_t i) {
        const auto row = static_cast<Eigen::Index>(i);
        for (core::SparseMatrix::InnerIterator it(in.weights, row); it; ++it) {
          if (it.value() == 0.0) continue;
          fmt::format_to(fmt::appender(out), FMT_COMPILE("{},{},{},"), in.k, row, it.col());
          append_g17(out, it.value());
          out.push_back('\n');
        }
      },
      text.weights);
  const core::TransmissionCount& round = figures.round;
  const core::TransmissionCount& cumulative = figures.total;
  text.rounds = fmt::format(
      "{},{:.17g},{:.17g},{:.17g},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", in.k, in.t,
      figures.mse, figures.disagreement, tau, in.active_links, round.ota, round.node_to_node,
      cumulative.ota, cumulative.node_to_node, hull, in.channel_events, count(in.transmitters),
      count(in.late), count(in.held), count(in.clipped), count(in.unnormalized), latency);
}

void RunRecorder::record(const InstantRecord& in) {
  std::vector<core::Vec2> shifted;
  shifted.reserve(in.agents.size());
  for (const AgentSample& a : in.agents) shifted.push_back(a.shifted());
  const double mse = core::formation_mse(shifted);
  const double disagreement = core::disagreement(shifted);
  const bool is_round = in.weights.size() != 0;
  const core::TransmissionCount round =
      is_round ? core::round_transmissions(in.active_links, run_.channel.duplex.groups)
               : core::TransmissionCount{};
  core::TransmissionCount cumulative = tally_.total;
  cumulative += round;
  const RoundFigures figures{mse, disagreement, round, cumulative};
  InstantText& text = text_;
  format_instant(in, shifted, figures, text);
  std::vector<TopicMessage> messages;
  if (mcap_ || live_) {
    messages = topics_.encode(in, shifted, figures);
  }
  try {
    write_parts(*agents_, text.agents);
    write_parts(*weights_, text.weights);
    agents_->flush();
    weights_->flush();
    if (mcap_) {
      mcap_->record(messages);
      mcap_->flush();
    }
    // Last, once the instant's other rows are on disk (see record()'s comment in the header).
    rounds_->write(text.rounds);
    rounds_->flush();
    agents_->commit();
    weights_->commit();
    rounds_->commit();
  } catch (...) {
    // The one that failed is cut back already; the others drop the instant too.
    agents_->abandon();
    weights_->abandon();
    rounds_->abandon();
    throw;
  }
  // On disk: now it counts.
  tally_.add_instant(in.t, mse, in.latency_ms);
  if (is_round) {
    tally_.add_round(round, in);
    tally_.add_agents(in.agents);
  }
  last_k_ = in.k;
  if (live_) live_->publish(std::move(messages));
}

nlohmann::json RunRecorder::summary(const nlohmann::json& extra) const {
  nlohmann::json summary = run_summary(run_, tally_, extra);
  if (mcap_) {
    summary["mcap"] = {{"bytes", mcap_->size()},
                       {"uncompressed_bytes", mcap_->uncompressed_size()}};
  }
  return summary;
}

namespace {

/// The first cell of a CSV line as an instant k; nullopt for a header or anything else.
std::optional<long long> instant_of(std::string_view line) {
  long long k = 0;
  const auto [end, ec] = std::from_chars(line.data(), line.data() + line.size(), k);
  if (ec != std::errc() || end == line.data() || (end != line.data() + line.size() && *end != ','))
    return std::nullopt;
  return k;
}

/// Cuts `path` after its last whole line (one ending in '\n') that is the header or a row of an
/// instant k <= `last` (rows are in the order of k: what follows is of later instants, or a part).
/// Reads only the file's tail, from 1 MiB on, doubling until it finds that line: agents.csv of a
/// long run does not fit in memory.
void cut_after_instant(const std::filesystem::path& path, long long last) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error("cannot read " + path.string() + ": " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::uintmax_t keep = 0;
  for (std::uintmax_t window = std::uintmax_t{1} << 20;; window *= 2) {
    const std::uintmax_t from = size > window ? size - window : 0;
    std::string tail(size - from, '\0');
    in.clear();
    in.seekg(static_cast<std::streamoff>(from));
    if (!in.read(tail.data(), static_cast<std::streamsize>(tail.size()))) {
      throw std::runtime_error("cannot read " + path.string());
    }
    // Whole lines from the end back; the piece before the first '\n' of a window that does not
    // start the file begins somewhere unknown.
    std::optional<std::uintmax_t> found;
    std::size_t end = tail.rfind('\n');
    while (end != std::string::npos && !found) {
      const std::size_t before = end == 0 ? std::string::npos : tail.rfind('\n', end - 1);
      if (before == std::string::npos && from > 0) break;
      const std::size_t begin = before == std::string::npos ? 0 : before + 1;
      const std::string_view line(tail.data() + begin, end - begin);
      const auto k = instant_of(line);
      if ((k && *k <= last) || (from + begin == 0)) found = from + end + 1;
      end = before;
    }
    if (found || from == 0) {
      keep = found.value_or(0);
      break;
    }
  }
  if (keep < size) {
    std::filesystem::resize_file(path, keep, ec);
    if (ec) throw WriteError(path, ec.value());
  }
}

/// Cells of a CSV line.
std::vector<std::string_view> cells_of(std::string_view line) {
  std::vector<std::string_view> cells;
  for (std::size_t from = 0;;) {
    const std::size_t comma = line.find(',', from);
    cells.push_back(line.substr(from, comma == std::string_view::npos ? line.npos : comma - from));
    if (comma == std::string_view::npos) return cells;
    from = comma + 1;
  }
}

}  // namespace

RecoveredRun recover_run(const std::filesystem::path& out_dir, const core::RunSpec& run) {
  const std::filesystem::path dir = out_dir / run.slug;
  const std::filesystem::path rounds = dir / "rounds.csv";
  cut_after_instant(rounds, std::numeric_limits<long long>::max());
  std::ifstream in(rounds, std::ios::binary);
  std::string line;
  if (!in || !std::getline(in, line)) {
    throw std::runtime_error(rounds.string() + ": no header row, expected one");
  }
  const std::vector<std::string> header_names = [&line] {
    const std::vector<std::string_view> cells = cells_of(line);  // views of `line`: copied
    return std::vector<std::string>(cells.begin(), cells.end());
  }();
  const auto column = [&](const char* name) {
    const auto it = std::find(header_names.begin(), header_names.end(), name);
    if (it == header_names.end()) {
      throw std::runtime_error(rounds.string() + ": no column '" + name + "', expected one");
    }
    return static_cast<std::size_t>(it - header_names.begin());
  };
  const std::size_t c_k = column("k"), c_t = column("t"), c_mse = column("mse"),
                    c_links = column("active_links"), c_ota = column("ota_transmissions"),
                    c_n2n = column("node_to_node_transmissions"), c_hull = column("hull_excess"),
                    c_events = column("channel_events"), c_tx = column("transmitters"),
                    c_late = column("late"), c_held = column("held"), c_clipped = column("clipped"),
                    c_unnormalized = column("unnormalized"), c_latency = column("latency_ms");
  RecoveredRun recovered;
  RunTally tally;
  bool last_is_round = false;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    const std::vector<std::string_view> cells = cells_of(line);
    const auto number = [&](std::size_t c) {
      const std::string cell(cells[c]);
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0') {
        throw std::runtime_error(fmt::format("{}:{}: {} = '{}', expected a number", rounds.string(),
                                             lineno, header_names[c], cell));
      }
      return v;
    };
    if (cells.size() != header_names.size()) {
      throw std::runtime_error(fmt::format("{}:{}: {} cells, expected {}", rounds.string(), lineno,
                                           cells.size(), header_names.size()));
    }
    recovered.last_instant = static_cast<int>(number(c_k));
    tally.add_instant(number(c_t), number(c_mse),
                      cells[c_latency].empty() ? -1.0 : number(c_latency));
    // The final instant t_K has no round: its counts are empty.
    last_is_round = !cells[c_tx].empty();
    if (last_is_round) {
      const core::TransmissionCount round{static_cast<long long>(number(c_ota)),
                                          static_cast<long long>(number(c_n2n))};
      InstantRecord counts;
      counts.active_links = static_cast<int>(number(c_links));
      counts.hull_excess = number(c_hull);
      counts.channel_events = static_cast<int>(number(c_events));
      counts.late = static_cast<int>(number(c_late));
      counts.held = static_cast<int>(number(c_held));
      counts.clipped = static_cast<int>(number(c_clipped));
      counts.unnormalized = static_cast<int>(number(c_unnormalized));
      tally.add_round(round, counts);
    }
  }
  recovered.finished = recovered.last_instant >= 0 && !last_is_round;
  for (const char* name : {"agents.csv", "weights.csv"}) {
    if (std::filesystem::exists(dir / name)) cut_after_instant(dir / name, recovered.last_instant);
  }
  recovered.summary = run_summary(run, tally);
  return recovered;
}

}  // namespace otaform::output
