#include "output/file_io.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_files.h"

namespace otaform::output {
namespace {

namespace fs = std::filesystem;
using testing::slurp;

fs::path file_io_dir(const std::string& name) { return testing::temp_dir("file_io_" + name); }

TEST(FileIo, AFullDeviceIsAnErrorNamingTheFileAndTheReason) {
  // /dev/full accepts the open and fails every write with ENOSPC, as a full disk does.
  try {
    write_file("/dev/full", std::string(100000, 'x'));
    FAIL() << "no error on /dev/full";
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error(), ENOSPC);
    EXPECT_EQ(e.path(), fs::path("/dev/full"));
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(FileIo, ABufferedWriteThatFailsIsReportedByFlush) {
  OutputFile file("/dev/full");
  file.write("a short line that fits in the buffer\n");  // buffered: no error yet

  EXPECT_THROW(file.flush(), WriteError);
  EXPECT_THROW(file.write("more"), WriteError);  // the file is closed after a failure
}

TEST(FileIo, AFileThatCannotBeOpenedNamesItself) {
  const fs::path missing = file_io_dir("open") / "no" / "such" / "dir" / "x.csv";
  try {
    OutputFile file(missing);
    FAIL() << "opened " << missing;
  } catch (const WriteError& e) {
    EXPECT_EQ(e.error(), ENOENT);
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos);
  }
}

TEST(FileIo, WritesEverythingInOrder) {
  const fs::path path = file_io_dir("order") / "a.csv";
  OutputFile file(path);
  file.write("k,t\n");
  file.flush();
  EXPECT_EQ(slurp(path), "k,t\n");  // flushed: on disk before close
  file.write("0,0\n");
  file.close();
  file.close();  // a second close does nothing

  EXPECT_EQ(slurp(path), "k,t\n0,0\n");
}

TEST(FileIo, AnAtomicWriteThatFailsKeepsTheOldFileAndLeavesNoPart) {
  const fs::path dir = file_io_dir("atomic");
  const fs::path path = dir / "summary.json";
  write_file_atomically(path, "{\"runs\": [1]}\n");
  // A directory where the temporary file should go makes the write fail.
  fs::create_directories(dir / "summary.json.tmp");

  EXPECT_THROW(write_file_atomically(path, "{\"runs\": [1, 2]}\n"), WriteError);
  EXPECT_EQ(slurp(path), "{\"runs\": [1]}\n");
  fs::remove_all(dir / "summary.json.tmp");
  write_file_atomically(path, "{}\n");
  EXPECT_EQ(slurp(path), "{}\n");
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
}

}  // namespace
}  // namespace otaform::output
