#pragma once
/// --live PORT, as `otaform sim`, `otaform run`, `otaform host` and otaform-orchestrator take it:
/// serve the live view (output/live_server.h: the Foxglove WebSocket protocol) on TCP port PORT.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace otaform::runtime {

/// Empty when `text` is a TCP port 0..65535 (0: any free one, which the log names), else
/// "--live = 70000, expected a TCP port in 0..65535 (0: any free port, named in the log)".
std::string live_port_error(const std::string& text);

/// Adds --live with its check to `app`; `port` is set when it is given. `help` ends the text.
CLI::Option* add_live_option(CLI::App& app, std::optional<std::uint16_t>& port,
                             const std::string& help = "");

}  // namespace otaform::runtime
