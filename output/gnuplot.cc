#include "output/gnuplot.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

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

std::string run_gnuplot_script(const std::filesystem::path& script, const std::string& text) {
  if (!have_gnuplot()) {
    return "gnuplot not found: skipped " + script.stem().string() +
           ".png (tools/setup.sh installs it)";
  }
  write_file(script, text);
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
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  return "gnuplot failed on " + path + " (" +
         (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                            : "signal " + std::to_string(WTERMSIG(status))) +
         ")";
}

}  // namespace otaform::output
