/// A run that cannot write its results says so: on a full disk (a small tmpfs) `otaform sim` and
/// `otaform run` end with a non-zero exit naming the file and the system's reason, never "wrote
/// .../summary.json", and what they leave on disk is never a truncated summary. Mounting a tmpfs
/// needs root (CAP_SYS_ADMIN); without it the cases skip, saying so. Domains 180..189.

#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "process_harness.h"

namespace {

using namespace otaform::system_test;  // NOLINT(google-build-using-namespace)

const std::string kBin = OTAFORM_BIN_DIR;
const std::string kPaper = std::string(OTAFORM_SCENARIOS_DIR) + "/paper.json";

/// A tmpfs of `bytes` mounted on a fresh directory, unmounted at the end.
class SmallDisk {
 public:
  SmallDisk(const std::string& tag, std::size_t bytes) : dir_(tag) {
    mount_ = dir_.path() / "disk";
    fs::create_directories(mount_);
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", mount_.c_str(), "tmpfs", 0, options.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs (needs root): ") + std::strerror(errno);
    }
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(mount_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  const fs::path& path() const { return mount_; }
  const fs::path& scratch() const { return dir_.path(); }

 private:
  TempDir dir_;
  fs::path mount_;
  bool mounted_ = false;
  std::string why_;
};

/// Every summary.json under `dir` is whole JSON (written atomically, never a part).
void expect_no_truncated_summary(const fs::path& dir) {
  std::error_code ec;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (entry.path().filename() != "summary.json") continue;
    const auto doc = nlohmann::json::parse(read_text(entry.path()), nullptr, false);
    EXPECT_FALSE(doc.is_discarded()) << entry.path() << " is not whole JSON";
  }
}

void expect_full_disk_reported(int code, const std::string& output, const fs::path& disk) {
  EXPECT_NE(code, 0) << output;
  EXPECT_NE(code, -1) << "still running at the deadline:\n" << output;
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_NE(output.find("cannot write " + disk.string()), std::string::npos)
      << "the message names no file on the full disk:\n"
      << output;
  EXPECT_EQ(output.find("wrote " + disk.string()), std::string::npos) << "claims success:\n"
                                                                      << output;
}

TEST(FullDisk, SimEndsWithAnErrorNamingTheFile) {
  SmallDisk disk("full_disk_sim", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";

  Child sim({kBin + "/otaform", "sim", kPaper, "--out", out.string(), "--no-plots"},
            disk.scratch() / "sim.log");
  const int code = sim.wait(std::chrono::seconds(60));

  expect_full_disk_reported(code, sim.output(), disk.path());
  expect_no_truncated_summary(out);
}

TEST(FullDisk, ADeploymentEndsWithAnErrorNamingTheFile) {
  SmallDisk disk("full_disk_run", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path out = disk.path() / "out";

  Child run(
      {kBin + "/otaform", "run", kPaper, "--out", out.string(), "--no-plots", "--domain", "180"},
      disk.scratch() / "run.log");
  const int code = run.wait(std::chrono::seconds(90));

  expect_full_disk_reported(code, run.output(), disk.path());
  expect_no_truncated_summary(out);
}

}  // namespace
