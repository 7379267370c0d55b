#include "runtime/live_option.h"

namespace otaform::runtime {

std::string live_port_error(const std::string& text) {
  const bool digits = !text.empty() && text.size() <= 5 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  if (digits && std::stoul(text) <= 65535) return "";
  return "--live = " + text +
         ", expected a TCP port in 0..65535 (0: any free port, named in the log)";
}

CLI::Option* add_live_option(CLI::App& app, std::optional<std::uint16_t>& port,
                             const std::string& help) {
  return app
      .add_option("--live", port,
                  "Serve the live view on TCP port PORT of every interface: the Foxglove "
                  "WebSocket protocol (in Foxglove: Open connection, Foxglove WebSocket, "
                  "ws://HOST:PORT; docs/watching.md); 0: any free port, named in the log" +
                      help)
      ->check(CLI::Validator([](std::string& v) { return live_port_error(v); }, "PORT"));
}

}  // namespace otaform::runtime
