#include "output/gnuplot.h"

#include <cstdlib>
#include <fstream>

namespace otaform::output {

bool have_gnuplot() {
  static const bool found = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  return found;
}

std::string gnuplot_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string run_gnuplot_script(const std::filesystem::path& script, const std::string& text) {
  if (!have_gnuplot()) {
    return "gnuplot not found: skipped " + script.stem().string() +
           ".png (tools/setup.sh installs it)";
  }
  std::ofstream(script) << text;
  const std::string cmd = "gnuplot " + gnuplot_quote(script.string()) + " 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) return "gnuplot failed on " + script.string() + " (exit " + std::to_string(rc) + ")";
  return "";
}

}  // namespace otaform::output
