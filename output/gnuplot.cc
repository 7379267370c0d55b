#include "output/gnuplot.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

#include "output/file_io.h"

extern char** environ;  // NOLINT: POSIX

namespace otaform::output {

bool have_gnuplot() {
  static const bool found = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  return found;
}

namespace {

/// Control characters (a line break would end the command or the data line) as spaces.
std::string printable(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  return out;
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  // Single quotes: gnuplot substitutes `commands` and processes backslashes inside double-quoted
  // strings, never inside single-quoted ones. A quote inside is a piece of its own ("'",
  // concatenated with .), as gnuplot 5.4 misreads the doubled '' at the start of a string.
  const std::string text = printable(s);
  if (text.find('\'') == std::string::npos) return "'" + text + "'";
  std::string out = "('";
  for (char c : text) out += c == '\'' ? std::string("'.\"'\".'") : std::string(1, c);
  return out + "')";
}

std::string gnuplot_data_text(const std::string& s) {
  std::string text = printable(s);
  for (char& c : text) {
    if (c == '"') c = '\'';
  }
  return "\"" + text + "\"";
}

namespace {

/// A string as gnuplot_quote writes it ('text', or ('a'."'".'b') around a quote), else nullopt.
std::optional<std::string> unquote(std::string_view e) {
  if (!e.empty() && e.front() == '(') {
    if (e.back() != ')') return std::nullopt;
    e = e.substr(1, e.size() - 2);
  }
  std::string out;
  while (!e.empty()) {
    if (e.front() == '\'') {
      const std::size_t close = e.find('\'', 1);
      if (close == std::string_view::npos) return std::nullopt;
      out += e.substr(1, close - 1);
      e.remove_prefix(close + 1);
    } else if (e.substr(0, 3) == "\"'\"") {
      out += '\'';
      e.remove_prefix(3);
    } else {
      return std::nullopt;
    }
    if (!e.empty()) {
      if (e.front() != '.') return std::nullopt;
      e.remove_prefix(1);
    }
  }
  return out;
}

}  // namespace

std::vector<std::filesystem::path> script_outputs(const std::string& text) {
  std::vector<std::filesystem::path> files;
  std::istringstream lines(text);
  constexpr std::string_view kSetOutput = "set output ";
  for (std::string line; std::getline(lines, line);) {
    std::string_view l = line;
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
    while (!l.empty() && (l.back() == ' ' || l.back() == '\r')) l.remove_suffix(1);
    if (l.substr(0, kSetOutput.size()) != kSetOutput) continue;
    if (auto name = unquote(l.substr(kSetOutput.size()))) files.emplace_back(*name);
  }
  return files;
}

std::string broken_figure(const std::filesystem::path& file) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return file.string() + " was not written (" + ec.message() + ")";
  if (size == 0) return file.string() + " is empty, expected a figure";
  if (file.extension() != ".png") return "";
  // A PNG ends with its IEND chunk: length 0, "IEND", the CRC of "IEND".
  constexpr unsigned char kIend[8] = {0x49, 0x45, 0x4E, 0x44, 0xAE, 0x42, 0x60, 0x82};
  unsigned char tail[8] = {};
  std::ifstream in(file, std::ios::binary);
  if (size >= sizeof tail) {
    in.seekg(static_cast<std::streamoff>(size - sizeof tail));
    in.read(reinterpret_cast<char*>(tail), sizeof tail);
  }
  if (size < sizeof tail || !in || std::memcmp(tail, kIend, sizeof tail) != 0) {
    return file.string() + " is cut short (" + std::to_string(size) +
           " bytes, not ending in the PNG IEND chunk): a full disk?";
  }
  return "";
}

std::string run_gnuplot_script(const std::filesystem::path& script, const std::string& text) {
  if (!have_gnuplot()) {
    return "gnuplot not found: skipped " + script.stem().string() +
           ".png (tools/setup.sh installs it)";
  }
  write_file(script, text);
  const std::vector<std::filesystem::path> outputs = script_outputs(text);
  for (const auto& file : outputs) {
    std::error_code ignored;  // none yet; an old one must not pass for the new
    std::filesystem::remove(file, ignored);
  }
  // gnuplot SCRIPT, started directly: no shell sees the path.
  std::string program = "gnuplot";
  std::string path = script.string();
  char* argv[] = {program.data(), path.data(), nullptr};
  pid_t pid = 0;
  if (const int err = posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ); err != 0) {
    return "gnuplot could not be started for " + path + ": " + std::strerror(err);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return "gnuplot on " + path + ": " + std::strerror(errno);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return "gnuplot failed on " + path + " (" +
           (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status))) +
           ")";
  }
  // gnuplot exits 0 over a figure a full disk cut short: what it wrote is looked at.
  std::string broken;
  for (const auto& file : outputs) {
    const std::string why = broken_figure(file);
    if (why.empty()) continue;
    std::error_code ignored;  // a cut-off figure is no figure: nothing to mistake for one
    const bool removed = std::filesystem::remove(file, ignored);
    broken += (broken.empty() ? "" : "; ") + why + (removed ? " (removed)" : "");
  }
  if (broken.empty()) return "";
  return "gnuplot on " + path + " exited 0, but " + broken;
}

}  // namespace otaform::output
