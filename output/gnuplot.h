#pragma once
/// Running gnuplot for the figures of an output directory (output/ plots, analysis figures,
/// sweep heatmaps): one place for finding it, quoting paths and running a script.

#include <filesystem>
#include <string>
#include <vector>

namespace otaform::output {

/// gnuplot is on the PATH (looked up once per process).
bool have_gnuplot();
/// A gnuplot string that gnuplot takes as plain text wherever a string goes (titles, labels,
/// file names): single-quoted (no `command` substitution, no backslash escapes), a quote inside
/// as a concatenated "'" piece, control characters (line breaks) as spaces.
std::string gnuplot_quote(const std::string& s);
/// A text column of an inline data block ($data << EOD): "..." with " as ' and control
/// characters as spaces (data lines are read literally, one line each).
std::string gnuplot_data_text(const std::string& s);
/// The files of a script's `set output` lines, as gnuplot_quote writes their names (a name in
/// another form is not listed).
std::vector<std::filesystem::path> script_outputs(const std::string& text);
/// Why `file`, which gnuplot was to write, is not a whole figure (missing, empty, a PNG without
/// its IEND chunk at the end: gnuplot exits 0 when a full disk cut it short); "" when it is.
std::string broken_figure(const std::filesystem::path& file);
/// Writes `text` to `script` and runs `gnuplot script` (no shell); an empty string on success,
/// else the reason. Success is gnuplot's exit 0 and every file of script_outputs(text) whole
/// (broken_figure): each is removed first, so that an old one cannot pass for it, and removed
/// again when it is broken. Throws WriteError when the script cannot be written.
std::string run_gnuplot_script(const std::filesystem::path& script, const std::string& text);

}  // namespace otaform::output
