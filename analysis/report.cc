#include "analysis/report.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config/json_file.h"
#include "output/file_io.h"

namespace otaform::analysis {
namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string number(const nlohmann::json& v, const char* format = "{:.3g}") {
  if (v.is_null()) return "&infin;";
  if (v.is_number()) return fmt::format(fmt::runtime(format), v.get<double>());
  return html_escape(v.dump());
}

std::string badge(const std::string& status) {
  const bool ok = status == "certified" || status == "converging";
  const bool bad = status == "diverging";
  return fmt::format("<span class=\"badge {}\">{}</span>", ok ? "ok" : (bad ? "bad" : "na"),
                     html_escape(status));
}

std::string figure(const std::filesystem::path& png, const std::string& caption) {
  // Left out like a figure gnuplot could not draw when it is no regular file of a figure's size
  // (after --no-plots the directory's old files are read: a FIFO there would block the open).
  constexpr std::size_t kMaxFigureBytes = std::size_t{64} << 20;
  if (!config::regular_file_error(png, kMaxFigureBytes).empty()) return "";
  std::ifstream f(png, std::ios::binary);
  if (!f) return "";
  std::stringstream ss;
  ss << f.rdbuf();
  return fmt::format(
      "<figure><img alt=\"{0}\" src=\"data:image/png;base64,{1}\"><figcaption>{0}</figcaption>"
      "</figure>\n",
      html_escape(caption), base64(ss.str()));
}

constexpr const char* kStyle = R"(
body{font-family:-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;max-width:1100px;
margin:2em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{margin-top:1.8em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;width:100%;font-size:.92em;margin:.6em 0}
th,td{border:1px solid #ddd;padding:.35em .5em;text-align:left;vertical-align:top}
th{background:#f4f6f8}td.n{text-align:right;font-variant-numeric:tabular-nums}
.badge{padding:.1em .5em;border-radius:.8em;font-size:.88em;white-space:nowrap}
.ok{background:#d4edda;color:#155724}.bad{background:#f8d7da;color:#721c24}
.na{background:#eceff1;color:#37474f}.meta{color:#666}.note{background:#fffbe6;
border-left:4px solid #f0c36d;padding:.6em 1em}
figure{margin:1em 0}img{max-width:100%;border:1px solid #eee}figcaption{color:#666;font-size:.9em}
code{background:#f4f6f8;padding:0 .25em})";

std::string summary_table(const nlohmann::json& runs) {
  std::string h =
      "<table><tr><th>run</th><th>outcome (simulated)</th><th>MSE t<sub>0</sub> &rarr; "
      "t<sub>K</sub></th><th>decay rate [1/s]</th><th>rounds</th><th>transmissions OTA / "
      "node-to-node</th><th>Theorem 1</th><th>Theorem 2 (a posteriori)</th></tr>\n";
  for (const auto& run : runs) {
    const auto& tr = run["transmissions"];
    const double ota = tr["ota"].get<double>(), n2n = tr["node_to_node"].get<double>();
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=n>{} &rarr; {}</td><td class=n>{}</td>"
        "<td class=n>{}</td><td class=n>{:.0f} / {:.0f} ({:.1f}&times; fewer)</td>",
        html_escape(run["label"].get<std::string>()), badge(run["outcome"].get<std::string>()),
        number(run["mse_initial"]), number(run["mse_final"]), number(run["decay_rate"]),
        run["rounds"].dump(), ota, n2n, ota > 0 ? n2n / ota : 0.0);
    if (!run.contains("theory")) {
      h += "<td colspan=2>not analyzed</td></tr>\n";
      continue;
    }
    const auto& t1 = run["theory"]["theorem1"];
    const auto& t2 = run["theory"]["theorem2"];
    h += fmt::format(
        "<td>{}<br><span class=meta>T* = {} s vs T<sub>min</sub> = {:g} s (L = {}, &mu; = "
        "{})</span></td><td>{}<br><span class=meta>worst margin {}; {} of {} rounds hold; "
        "&sigma;<sub>min</sub> = {}, L = {}, bound {}</span></td></tr>\n",
        badge(t1["status"].get<std::string>()), number(t1["T_star"], "{:.4g}"),
        t1["T_min"].get<double>(), t1["L"].dump(), number(t1["mu"]),
        badge(t2["status"].get<std::string>()), number(t2["min_margin"]),
        t2["rounds_holding"].dump(), t2["rounds"].dump(), number(t2["sigma_min"]), t2["L"].dump(),
        number(t2["bound"]));
  }
  return h + "</table>\n";
}

/// What the channel did to a run: whether the aggregates stayed convex combinations
/// (hull_excess_max), the timeline events and the injections. Empty for summaries written before
/// these fields existed.
std::string channel_facts(const nlohmann::json& run) {
  std::string h;
  if (run.contains("hull_excess_max")) {
    const double x = run["hull_excess_max"].get<double>();
    h += x <= 1e-9 ? fmt::format(
                         "<p>Every aggregate was a convex combination of what its receiver heard "
                         "(largest distance from that hull: {:.2g} m, round-off).</p>\n",
                         x)
                   : fmt::format(
                         "<p><b>Aggregates left the convex hull</b> of what their receivers heard, "
                         "by up to {:.3g} m: slot drift or receiver noise break the TDMA "
                         "assumption (rounds.csv <code>hull_excess</code>).</p>\n",
                         x);
  }
  if (run.contains("clipped_transmissions") || run.contains("duplex_groups")) {
    h += fmt::format(
        "<p>Over the radio: {} component transmission{} clipped by the power budget, {} "
        "reception{} with a normalization power too low to decode (held){} (rounds.csv "
        "<code>clipped</code>, <code>unnormalized</code>).</p>\n",
        run.value("clipped_transmissions", 0),
        run.value("clipped_transmissions", 0) == 1 ? "" : "s",
        run.value("unnormalized_receptions", 0),
        run.value("unnormalized_receptions", 0) == 1 ? "" : "s",
        run.contains("duplex_groups")
            ? fmt::format("; half duplex in {} groups, {} slots a round",
                          run["duplex_groups"].get<int>(), 3 * run["duplex_groups"].get<int>())
            : std::string());
  }
  const int events = run.value("channel_events", 0);
  const auto injections = run.value("injections", nlohmann::json::array());
  if (events > 0) {
    h += fmt::format("<p>{} channel event{} took effect ({} injected while it ran).</p>\n", events,
                     events == 1 ? "" : "s", injections.size());
  }
  if (!injections.empty()) {
    h += "<ul>\n";
    for (const auto& injection : injections) {
      h += fmt::format("<li>round {} (t = {} s): <code>{}</code> from {}</li>\n",
                       injection.value("applied_round", -1), number(injection["applied_t"]),
                       html_escape(injection.value("event", nlohmann::json()).dump()),
                       html_escape(injection.value("issuer", std::string("?"))));
    }
    h += "</ul>\n";
  }
  return h;
}

/// How the run's clock kept time: the clock, the tick jitter against the wall clock and what
/// missed its slot (deadline clock), per agent. Empty for a lockstep run that missed nothing.
std::string clock_facts(const nlohmann::json& run) {
  std::string h;
  const std::string clock = run.value("clock", std::string());
  if (run.contains("tick_jitter_ms") && run["tick_jitter_ms"].contains("p50")) {
    const auto& j = run["tick_jitter_ms"];
    h += fmt::format(
        "<p>Clock <b>{}</b> at {} &times; real time: ticks went out {} ms (p50), {} ms (p99), {} "
        "ms (max) after they were due.</p>\n",
        html_escape(clock), number(run.value("real_time_factor", nlohmann::json())),
        number(j["p50"], "{:.3g}"), number(j["p99"], "{:.3g}"), number(j["max"], "{:.3g}"));
  }
  const long long late = run.value("late_broadcasts", 0LL);
  const long long held = run.value("held_references", 0LL);
  if (late == 0 && held == 0) {
    if (clock == "deadline") h += "<p>Every broadcast made its slot; no reference was held.</p>\n";
    return h;
  }
  h += fmt::format(
      "<p><b>{} broadcast{} missed {} slot</b> (deadline-miss rate {}) and {} reference{} "
      "{} held (rounds.csv <code>late</code>, <code>held</code>; the replay is in "
      "scenario.json).</p>\n",
      late, late == 1 ? "" : "s", late == 1 ? "its" : "their",
      number(run.value("deadline_miss_rate", nlohmann::json()), "{:.3g}"), held,
      held == 1 ? "" : "s", held == 1 ? "was" : "were");
  if (run.contains("agents")) {
    h += "<table><tr><th>agent</th><th>slots missed</th><th>references held</th></tr>\n";
    for (const auto& a : run["agents"]) {
      h += fmt::format("<tr><td>{}</td><td class=n>{}</td><td class=n>{}</td></tr>\n",
                       a.value("agent", -1), a.value("slots_missed", 0),
                       a.value("references_held", 0));
    }
    h += "</table>\n";
  }
  return h;
}

std::string run_details(const nlohmann::json& run) {
  if (!run.contains("theory")) return "";
  const auto& t = run["theory"];
  std::string h = fmt::format("<h3>{}</h3>\n", html_escape(run["label"].get<std::string>()));
  h += channel_facts(run);
  h += clock_facts(run);
  h += "<table><tr><th>window L</th>";
  for (const auto& w : t["mixing"]["curve"]) h += "<th>" + w["L"].dump() + "</th>";
  h += "</tr><tr><td>max<sub>k</sub> &tau;<sub>1</sub> of the window product</td>";
  for (const auto& w : t["mixing"]["curve"])
    h += "<td class=n>" + number(w["tau1_worst"], "{:.4f}") + "</td>";
  h += "</tr><tr><td>&mu; (Assumption 2)</td>";
  for (const auto& w : t["mixing"]["curve"])
    h += "<td class=n>" + number(w["mu"], "{:.3g}") + "</td>";
  h += "</tr><tr><td>Theorem 1 T* [s]</td>";
  for (const auto& w : t["mixing"]["curve"])
    h += "<td class=n>" + number(w["T_star"], "{:.4g}") + "</td>";
  h += "</tr></table>\n<table><tr><th>agent</th><th>C</th><th>&lambda; [1/s]</th><th>source</th>"
       "<th>max<sub>k</sub> tight &sigma;&beta;</th></tr>\n";
  const auto& agents = t["tracking"]["agents"];
  const auto& worst = t["theorem2"]["agent_max_sigma_beta"];
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& a = agents[i];
    std::string source =
        a["source"].get<std::string>() == "closed_form"
            ? "closed form"
            : fmt::format("step-response fit, R&sup2; = {:.4f} ({} responses)",
                          a["fit"]["r_squared"].get<double>(), a["fit"]["responses"].get<int>());
    h += fmt::format(
        "<tr><td>{}</td><td class=n>{}</td><td class=n>{}</td><td>{}</td>"
        "<td class=n>{}</td></tr>\n",
        a["agent"].dump(), number(a["C"], "{:.4g}"), number(a["lambda"], "{:.4g}"), source,
        i < worst.size() ? number(worst[i]) : "");
  }
  return h + "</table>\n<p class=meta>" + html_escape(t["theorem1"]["reason"].get<std::string>()) +
         "</p>\n";
}

}  // namespace

std::string base64(const std::string& bytes) {
  static constexpr char kTable[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += kTable[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void write_report(const std::filesystem::path& dir, const nlohmann::json& summary) {
  const nlohmann::json& runs = summary["runs"];
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8><title>otaform report: "
    << html_escape(summary.value("scenario", "")) << "</title><style>" << kStyle
    << "</style></head><body>\n";
  h << fmt::format(
      "<h1>otaform report: {}</h1><p class=meta>mode <code>{}</code> &middot; seed {} &middot; "
      "scenario hash <code>{}</code> &middot; {} runs</p>\n",
      html_escape(summary.value("scenario", "")), html_escape(summary.value("mode", "")),
      summary.value("seed", nlohmann::json()).dump(),
      html_escape(summary.value("scenario_hash", "")), runs.size());
  if (const std::string status = summary.value("status", "complete"); status != "complete") {
    const nlohmann::json failure = summary.value("failure", nlohmann::json::object());
    h << fmt::format(
        "<p class=note><b>This deployment did not finish ({}).</b> {} &middot; process "
        "<code>{}</code> &middot; run <code>{}</code> broke off after instant {}; what follows is "
        "what was recorded up to then.</p>\n",
        html_escape(status), html_escape(failure.value("reason", "no reason recorded")),
        html_escape(failure.value("process", "?")), html_escape(failure.value("run", "?")),
        failure.value("last_instant", nlohmann::json()).dump());
  }
  h << "<p class=note><b>How to read the theory columns.</b> The paper gives two "
       "<i>sufficient</i> conditions. <b>certified</b>: the condition holds for this realised run "
       "(Theorem 1: the shortest period T<sub>min</sub> exceeds T*, from the agents' (C, &lambda;) "
       "and the channel's mixing (L, &mu;); Theorem 2: every agent's tight &sigma;&beta; stays "
       "below &frac12;((1+&sigma;<sub>min</sub><sup>L</sup>&mu;)<sup>1/L</sup>&minus;1) in every "
       "round), so the formation is reached. <b>not certified</b>: the condition fails; that says "
       "nothing about convergence either way &mdash; the <i>outcome</i> column is what the "
       "simulation did.</p>\n";
  h << "<h2>Summary</h2>\n" << summary_table(runs);
  h << "<h2>Formation error</h2>\n" << figure(dir / "mse.png", "Formation MSE over time");
  h << "<h2>Transmissions</h2>\n"
    << figure(dir / "transmissions.png",
              "Cumulative orthogonal transmissions: over the air (3 per round) vs node-to-node "
              "(2 per active link)");
  h << "<h2>Channel mixing (Assumption 2)</h2>\n"
    << figure(dir / "tau1.png", "tau_1 of each round's H_k and of the window product")
    << figure(dir / "mixing.png", "mu_L = 1 - max_k tau_1(H_{k+L-1}...H_k) per window length");
  h << "<h2>Certificate margins (Theorem 2, a posteriori)</h2>\n"
    << figure(dir / "margins.png",
              "max over agents of the tight sigma*beta per round against the bound: "
              "margin = bound - sigma*beta");
  h << "<h2>Per run</h2>\n";
  for (const auto& run : runs) {
    h << run_details(run);
    const std::string slug = run["slug"].get<std::string>();
    h << figure(dir / slug / "trajectories.png",
                "Trajectories: " + run["label"].get<std::string>());
  }
  h << "<p class=meta>Generated by <code>otaform analyze</code>. Files: summary.json (the "
       "<code>theory</code> object per run), &lt;run&gt;/theory.csv, &lt;run&gt;/mixing.csv; "
       "method in docs/theory.md.</p></body></html>\n";
  output::write_file(dir / "report.html", h.str());
}

}  // namespace otaform::analysis
