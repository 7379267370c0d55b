#pragma once
/// Running gnuplot for the figures of an output directory (output/ plots, analysis figures,
/// sweep heatmaps): one place for finding it, quoting paths and running a script.

#include <filesystem>
#include <string>

namespace otaform::output {

/// gnuplot is on the PATH (looked up once per process).
bool have_gnuplot();
/// A gnuplot string literal: "..." with " and \ escaped.
std::string gnuplot_quote(const std::string& s);
/// Writes `text` to `script` and runs it; an empty string on success, else the reason.
std::string run_gnuplot_script(const std::filesystem::path& script, const std::string& text);

}  // namespace otaform::output
