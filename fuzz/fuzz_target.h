#pragma once
/// What every otaform fuzz target shares (docs/fuzzing.md). A target defines
/// LLVMFuzzerTestOneInput: libFuzzer drives it in the fuzz build (OTAFORM_FUZZ=ON, clang), and
/// fuzz/replay_main.cc drives it over the seed corpus and the saved regressions in the main build.
///
/// Rules of a target: a config::ScenarioError (or a wire sample that does not deserialize) is the
/// input being refused, a normal outcome. Any other exception escapes (std::terminate at the throw
/// site, so the stack names it), and a broken property calls finding(): both are crashes to
/// libFuzzer and to the replay driver.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace otaform::fuzz {

/// A property of the code under test does not hold for this input: says which and aborts.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "otaform fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// The input was refused (the normal outcome); with OTAFORM_FUZZ_VERBOSE set, says why (to see
/// what a seed or a saved input reaches).
inline void refused(const std::exception& why) {
  static const bool verbose = std::getenv("OTAFORM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %s\n", why.what());
}

/// The input was accepted; with OTAFORM_FUZZ_VERBOSE set, says so.
inline void accepted(const char* what) {
  static const bool verbose = std::getenv("OTAFORM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "accepted: %s\n", what);
}

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A fresh directory of this process (removed at exit), for the files a target's inputs may
/// name (e.g. trace files next to a scenario).
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("otaform_fuzz_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Writes `text` to `name` in the directory.
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace otaform::fuzz
