#pragma once
/// Linux network namespaces standing in for hosts (the multi-host and scale tests): a namespace
/// per host, veth pairs between them, a LAN on a bridge, commands run inside a host with
/// `ip netns exec`. Needs CAP_NET_ADMIN and CAP_SYS_ADMIN (SKIP_WITHOUT_NETNS_PRIVILEGE skips
/// the test without them). Namespaces are named otaform-mh-<pid>-<test>-<host>, so parallel
/// runs cannot collide, and Hosts deletes every one it made, also when the test fails. Traffic
/// only ever goes to loopback or to these namespaces.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "process_harness.h"

namespace otaform::system_test {

inline std::string find_ip() {
  for (const char* path : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
    if (fs::exists(path)) return path;
  }
  return "";
}

/// Why this process cannot build the test network, or "" when it can: `ip netns add` needs
/// CAP_SYS_ADMIN (it mounts under /run/netns), veths and addresses need CAP_NET_ADMIN.
inline std::string missing_privilege() {
  constexpr int kCapNetAdmin = 12;
  constexpr int kCapSysAdmin = 21;
  std::istringstream status(read_text("/proc/self/status"));
  std::uint64_t effective = 0;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("CapEff:", 0) == 0) effective = std::stoull(line.substr(7), nullptr, 16);
  }
  const bool net_admin = (effective >> kCapNetAdmin) & 1U;
  const bool sys_admin = (effective >> kCapSysAdmin) & 1U;
  if (net_admin && sys_admin) return "";
  return "creating network namespaces needs CAP_NET_ADMIN and CAP_SYS_ADMIN (run as root); this "
         "process has CapEff = " +
         std::to_string(effective) + " (euid " + std::to_string(::geteuid()) + ")";
}

#define SKIP_WITHOUT_NETNS_PRIVILEGE()                 \
  do {                                                 \
    const std::string why = missing_privilege();       \
    if (!why.empty()) GTEST_SKIP() << why;             \
    ASSERT_FALSE(find_ip().empty()) << "no ip binary"; \
  } while (false)

struct ByteCounters {
  std::uint64_t rx = 0;
  std::uint64_t tx = 0;
};

/// Network namespaces standing in for hosts. The destructor deletes every namespace it made.
class Hosts {
 public:
  Hosts(const std::string& test, const fs::path& scratch)
      : prefix_("otaform-mh-" + std::to_string(::getpid()) + "-" + test + "-"),
        log_(scratch / "ip.log"),
        ip_(find_ip()) {}
  Hosts(const Hosts&) = delete;
  Hosts& operator=(const Hosts&) = delete;
  ~Hosts() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
      run_to_completion({ip_, "netns", "del", *it}, log_, milliseconds(10000));
    }
  }

  std::string ns(const std::string& host) const { return prefix_ + host; }

  /// Runs `ip ARGS`; on failure, false and the command with its output in error().
  bool ip(const std::vector<std::string>& args) {
    std::vector<std::string> argv{ip_};
    argv.insert(argv.end(), args.begin(), args.end());
    if (run_to_completion(argv, log_, milliseconds(10000)) == 0) return true;
    error_ = "failed:";
    for (const auto& a : argv) error_ += " " + a;
    error_ += "\n" + read_text(log_);
    return false;
  }
  /// `ip ARGS` inside the host's namespace.
  bool in(const std::string& host, std::vector<std::string> args) {
    args.insert(args.begin(), {"-n", ns(host)});
    return ip(args);
  }
  /// A namespace for `host`, its loopback up (local processes talk through it).
  bool add(const std::string& host) {
    if (!ip({"netns", "add", ns(host)})) return false;
    made_.push_back(ns(host));
    return in(host, {"link", "set", "lo", "up"});
  }
  /// A veth pair, created right inside the two namespaces: `name_a` in a, `name_b` in b.
  bool link(const std::string& a, const std::string& name_a, const std::string& b,
            const std::string& name_b) {
    return ip({"link", "add", name_a, "netns", ns(a), "type", "veth", "peer", "name", name_b,
               "netns", ns(b)});
  }
  /// argv running `command` inside the host's namespace.
  std::vector<std::string> exec(const std::string& host, std::vector<std::string> command) const {
    command.insert(command.begin(), {ip_, "netns", "exec", ns(host)});
    return command;
  }
  std::optional<ByteCounters> counters(const std::string& host, const std::string& dev) {
    if (!in(host, {"-s", "-j", "link", "show", "dev", dev})) return std::nullopt;
    const auto j = nlohmann::json::parse(read_text(log_), nullptr, false);
    if (!j.is_array() || j.empty() || !j[0].contains("stats64")) {
      error_ = "ip -s -j link show: unexpected output " + read_text(log_);
      return std::nullopt;
    }
    const auto& stats = j[0]["stats64"];
    return ByteCounters{stats["rx"]["bytes"].get<std::uint64_t>(),
                        stats["tx"]["bytes"].get<std::uint64_t>()};
  }
  /// Waits until the interface is running (carrier on): the kernel's link watch may report that
  /// up to a second after `ip link set up`, and transport udp only takes running interfaces.
  bool wait_running(const std::string& host, const std::string& dev, milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    std::string state;
    while (Clock::now() < deadline) {
      if (!in(host, {"-j", "link", "show", "dev", dev})) return false;
      const auto j = nlohmann::json::parse(read_text(log_), nullptr, false);
      state = j.is_array() && !j.empty() ? j[0].value("operstate", "?") : "?";
      if (state == "UP") return true;
      std::this_thread::sleep_for(milliseconds(50));
    }
    error_ = dev + " in " + ns(host) + " is not running after " + std::to_string(timeout.count()) +
             " ms (operstate " + state + ")";
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  std::string prefix_;
  fs::path log_;
  std::string ip_;
  std::vector<std::string> made_;
  std::string error_;
};

/// argv of `otaform host SCENARIO --roles ROLES --domain D --transport T --out OUT --no-plots`
/// followed by `extra` (`bin`: the directory of the otaform binaries).
inline std::vector<std::string> host_argv(const std::string& bin, const std::string& scenario,
                                          const std::string& roles, int domain, const fs::path& out,
                                          const std::vector<std::string>& extra = {},
                                          const std::string& transport = "udp") {
  std::vector<std::string> argv = {
      bin + "/otaform",       "host",        scenario,  "--roles", roles,        "--domain",
      std::to_string(domain), "--transport", transport, "--out",   out.string(), "--no-plots"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

/// One LAN: a bridge in host "o" (10.77.0.1/24) with `members` on it, the first at 10.77.0.2,
/// the next at .3, ... (each with its eth0; "a" and "b" unless told).
inline void build_lan(Hosts& net, const std::vector<std::string>& members = {"a", "b"}) {
  ASSERT_TRUE(net.add("o")) << net.error();
  for (const auto& host : members) ASSERT_TRUE(net.add(host)) << net.error();
  ASSERT_TRUE(net.in("o", {"link", "add", "br0", "type", "bridge"})) << net.error();
  ASSERT_TRUE(net.in("o", {"addr", "add", "10.77.0.1/24", "dev", "br0"})) << net.error();
  ASSERT_TRUE(net.in("o", {"link", "set", "br0", "up"})) << net.error();
  for (std::size_t m = 0; m < members.size(); ++m) {
    const std::string& host = members[m];
    const std::string address = "10.77.0." + std::to_string(m + 2) + "/24";
    const std::string port = "port-" + host;
    ASSERT_TRUE(net.link(host, "eth0", "o", port)) << net.error();
    ASSERT_TRUE(net.in("o", {"link", "set", port, "master", "br0"})) << net.error();
    ASSERT_TRUE(net.in("o", {"link", "set", port, "up"})) << net.error();
    ASSERT_TRUE(net.in(host, {"addr", "add", address, "dev", "eth0"})) << net.error();
    ASSERT_TRUE(net.in(host, {"link", "set", "eth0", "up"})) << net.error();
  }
  ASSERT_TRUE(net.wait_running("o", "br0", milliseconds(5000))) << net.error();
  for (const auto& host : members) {
    ASSERT_TRUE(net.wait_running(host, "eth0", milliseconds(5000))) << net.error();
  }
}

}  // namespace otaform::system_test
