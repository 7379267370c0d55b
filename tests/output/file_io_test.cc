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

/// Rows of `width` bytes (the last one a newline), numbered.
std::string numbered_row(int i, std::size_t width) {
  std::string r = std::to_string(i) + ",";
  r.resize(width - 1, 'x');
  return r + "\n";
}

TEST(FileIo, ACommittedFileCutOffByAFullDiskEndsWithItsLastWholeRow) {
  const fs::path path = file_io_dir("cut") / "agents.csv";
  std::string committed;
  {
    // 1000 bytes is not a multiple of the rows' 37: the system takes part of the row that fails.
    const testing::FileSizeLimit limit(1000);
    OutputFile file(path);
    try {
      for (int i = 0; i < 1000; ++i) {
        const std::string r = numbered_row(i, 37);
        file.write(r);
        file.commit();
        committed += r;
      }
      FAIL() << "no error beyond the file size limit";
    } catch (const WriteError& e) {
      EXPECT_EQ(e.error(), EFBIG) << e.what();
      EXPECT_EQ(e.path(), path);
    }
    EXPECT_THROW(file.write("more"), WriteError);  // closed after the failure
  }
  const std::string text = slurp(path);
  EXPECT_EQ(text, committed) << "the file is not cut back to its last commit";
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.size(), 1000 / 37 * 37u);
}

TEST(FileIo, AFileWrittenInPiecesOfSeveralRowsKeepsWholePieces) {
  // Several rows between commits (an instant's rows of every agent): the piece cut off goes
  // whole, even those of its rows that did fit.
  const fs::path path = file_io_dir("pieces") / "weights.csv";
  std::string committed;
  {
    const testing::FileSizeLimit limit(1000);
    OutputFile file(path);
    try {
      for (int k = 0; k < 100; ++k) {
        std::string piece;
        for (int i = 0; i < 4; ++i) piece += numbered_row(k * 4 + i, 30);
        file.write(piece);
        file.commit();
        committed += piece;
      }
      FAIL() << "no error beyond the file size limit";
    } catch (const WriteError&) {
    }
  }
  EXPECT_EQ(slurp(path), committed);
  EXPECT_EQ(committed.size(), 1000 / 120 * 120u);
}

TEST(FileIo, AbandonCutsBackToTheLastCommitAndCloses) {
  const fs::path path = file_io_dir("abandon") / "rounds.csv";
  OutputFile file(path);
  file.write("k,t\n0,0\n");
  file.commit();
  EXPECT_EQ(file.committed_size(), 8u);
  file.write("1,0.1\n");
  file.flush();  // on disk, but not whole as far as its writer knows (another file failed)
  file.write("2,0.");

  file.abandon();

  EXPECT_EQ(slurp(path), "k,t\n0,0\n");
  EXPECT_THROW(file.write("2,0.2\n"), WriteError);
  file.close();  // closed already: nothing to do
  EXPECT_EQ(slurp(path), "k,t\n0,0\n");
}

TEST(FileIo, AFileNeverCommittedKeepsWhatArrived) {
  // An MCAP recording is never committed: its readers take a cut-off tail, and what did arrive
  // of it is worth keeping.
  const fs::path path = file_io_dir("uncommitted") / "run.mcap";
  {
    const testing::FileSizeLimit limit(1000);
    OutputFile file(path);
    file.write(std::string(600, 'a'));
    file.flush();
    file.write(std::string(600, 'b'));
    EXPECT_THROW(file.flush(), WriteError);
  }
  EXPECT_EQ(fs::file_size(path), 1000u);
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
