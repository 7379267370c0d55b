#pragma once
/// `--domain D` for every command and process that joins a DDS domain (and the benchmarks): one
/// range, 0..idl::kMaxDomain, checked by CLI11 before anything runs (a usage error, exit 64).
/// Header-only: it needs CLI11 and idl/participant_options.h's constant, not the libraries.

#include <CLI/CLI.hpp>
#include <string>

#include "idl/participant_options.h"

namespace otaform::runtime {

/// Adds --domain to `app` into `domain` (an int, or an optional one when the default is
/// resolved later); the help reads "DDS domain id 0..232 (<default_from>)".
template <typename T>
CLI::Option* add_domain_option(CLI::App& app, T& domain, const std::string& default_from) {
  return app
      .add_option("--domain", domain,
                  "DDS domain id 0.." + std::to_string(idl::kMaxDomain) + " (" + default_from + ")")
      ->check(CLI::Range(0, idl::kMaxDomain));
}

}  // namespace otaform::runtime
