/// Hostile JSON is refused with a reason before anything recurses over it or reads it forever.

#include "config/json_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/scenario_error.h"
#include "scenario_samples.h"
#include "temp_dir.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using ::testing::HasSubstr;
using testing::TempDir;

std::string parse_error(const std::string& text) {
  return error_of([&] { parse_json_text(text, "doc.json"); });
}

TEST(JsonFile, ReadsWhatNlohmannReads) {
  const std::filesystem::path scenarios = std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scenarios)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const json expected = json::parse(in);

    EXPECT_EQ(read_json_file(entry.path()), expected) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 10);
  EXPECT_EQ(parse_json_text("[1, -2, 3.5, \"x\", null, true, {\"a\": [[], {}]}]", "d"),
            json::parse("[1, -2, 3.5, \"x\", null, true, {\"a\": [[], {}]}]"));
  EXPECT_EQ(parse_json_text("7", "d"), json(7));
}

TEST(JsonFile, ANumberBeyondADoubleNamesItsField) {
  const std::string error = parse_error("{\"base\": {\"timing\": {\"T\": 1e999}}}");

  EXPECT_THAT(error, HasSubstr("doc.json: base.timing.T = 1e999"));
  EXPECT_THAT(error, HasSubstr("expected a number within"));
  EXPECT_THAT(parse_error("{\"runs\": [{}, {\"seed\": -1e400}]}"), HasSubstr("runs[1].seed"));
}

TEST(JsonFile, ADuplicateFieldIsRefusedWithItsPath) {
  EXPECT_THAT(parse_error("{\"base\": {\"timing\": {\"T\": 0.1, \"T\": 0.2}}}"),
              HasSubstr("doc.json: base.timing.T: duplicate field 'T'"));
  EXPECT_THAT(parse_error("{\"a\": [{\"x\": 1}, {\"y\": 1, \"y\": 2}]}"),
              HasSubstr("a[1].y: duplicate field 'y'"));
  // The same key in two objects is no duplicate.
  EXPECT_EQ(parse_json_text("[{\"x\": 1}, {\"x\": 2}]", "d").size(), 2U);
}

TEST(JsonFile, DeepNestingIsRefusedWithoutRecursion) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');

  EXPECT_THAT(parse_error(deep), HasSubstr("nesting deeper than 64 levels"));
  std::string objects;
  for (int k = 0; k < 30000; ++k) objects += "{\"a\":";
  objects += "1" + std::string(30000, '}');
  EXPECT_THAT(parse_error(objects), HasSubstr("nesting deeper than 64"));
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW(parse_json_text(ok, "d"));
}

TEST(JsonFile, SyntaxErrorsGiveLineColumnAndAShortMessage) {
  EXPECT_THAT(parse_error("{\n  \"a\": 1,\n  \"b\": ]\n}"),
              HasSubstr("doc.json: invalid JSON at line 3, column"));
  // A long string with a control character: the message quotes only the beginning of it.
  const std::string text = "{\"name\": \"" + std::string(50000, 'x') + "\x01\"}";
  const std::string error = parse_error(text);
  EXPECT_THAT(error, HasSubstr("invalid JSON"));
  EXPECT_LT(error.size(), 400U) << error.substr(0, 400);
  EXPECT_THAT(parse_error("{} x"), HasSubstr("invalid JSON"));
  EXPECT_THAT(parse_error(""), HasSubstr("invalid JSON"));
}

TEST(JsonFile, RefusesWhatIsNotARegularFileOrTooLarge) {
  const TempDir dir;
  const auto fifo = dir.path() / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);

  EXPECT_THAT(error_of([&] { read_json_file(fifo); }), HasSubstr("expected a regular file"));
  EXPECT_THAT(error_of([&] { read_json_file("/dev/zero"); }), HasSubstr("expected a regular file"));
  EXPECT_THAT(error_of([&] { read_json_file(dir.path()); }), HasSubstr("expected a regular file"));
  const auto big = dir.write("big.json", "[" + std::string(2000, ' ') + "]");
  EXPECT_THAT(error_of([&] { read_json_file(big, 1000); }),
              HasSubstr("expected a file of at most 1000 bytes, it has 2002 bytes"));
  EXPECT_THAT(error_of([&] { parse_json_text(std::string(2000, ' '), "cmd", 1000); }),
              HasSubstr("cmd: expected at most 1000 bytes"));
}

TEST(JsonFile, AnIntegerLiteralBeyond64BitsIsRefusedAsAnInteger) {
  // nlohmann reads these as doubles: "count = 1.8446744073709552e+19, expected an integer count"
  // named a number nobody wrote.
  EXPECT_THAT(parse_error("{\"base\": {\"agents\": {\"count\": 18446744073709551616}}}"),
              HasSubstr("doc.json: base.agents.count = 18446744073709551616, expected an integer "
                        "below 2^63 = 9223372036854775808"));
  EXPECT_THAT(parse_error("{\"seeds\": [1, -18446744073709551616]}"),
              HasSubstr("doc.json: seeds[1] = -18446744073709551616, expected an integer of at "
                        "least -2^63"));
  // A literal of 5000 digits is quoted only in part.
  const std::string digits = parse_error("{\"n\": " + std::string(5000, '9') + "}");
  EXPECT_THAT(digits, HasSubstr("doc.json: n = 999"));
  EXPECT_THAT(digits, HasSubstr("expected an integer below 2^63"));
  EXPECT_LT(digits.size(), 400U);
  // Written as numbers with a fraction or an exponent they are doubles, as before.
  EXPECT_EQ(parse_json_text("[18446744073709551616.0, 1e30, -1E19, 2.5]", "d"),
            json::parse("[18446744073709551616.0, 1e30, -1E19, 2.5]"));
  EXPECT_EQ(parse_json_text("[-9223372036854775808, 9223372036854775807]", "d"),
            json::parse("[-9223372036854775808, 9223372036854775807]"));
}

TEST(JsonFile, RegularFileErrorSaysWhyWithoutOpeningTheFile) {
  const TempDir dir;
  const auto fifo = dir.path() / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto small = dir.write("small.csv", "k\n0\n");

  EXPECT_EQ(regular_file_error(small, 1000), "");
  // A FIFO without a writer would block an open: this returns at once.
  EXPECT_EQ(regular_file_error(fifo, 1000),
            "expected a regular file (not a directory, FIFO, socket or device)");
  EXPECT_EQ(regular_file_error("/dev/zero", 1000),
            "expected a regular file (not a directory, FIFO, socket or device)");
  std::filesystem::create_symlink("/dev/zero", dir.path() / "zero.csv");
  EXPECT_EQ(regular_file_error(dir.path() / "zero.csv", 1000),
            "expected a regular file (not a directory, FIFO, socket or device)");
  EXPECT_EQ(regular_file_error(dir.path(), 1000),
            "expected a regular file (not a directory, FIFO, socket or device)");
  EXPECT_EQ(regular_file_error(small, 3), "expected a file of at most 3 bytes, it has 4 bytes");
  EXPECT_EQ(regular_file_error(dir.path() / "none.csv", 1000),
            "cannot open the file (it does not exist)");
  // std::filesystem's throwing calls said "filesystem error: status: File name too long [...]".
  EXPECT_EQ(regular_file_error(dir.path() / std::string(300, 'x'), 1000),
            "cannot open the file (File name too long)");
}

TEST(JsonFile, ReadRegularFileIsBoundedAndRefusesWhatIsNotARegularFile) {
  const TempDir dir;
  const auto fifo = dir.path() / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto text = dir.write("cmd.json", "{\"leave\": [1]}");

  EXPECT_EQ(read_regular_file(text, 64 * 1024), "{\"leave\": [1]}");
  EXPECT_THAT(error_of([&] { read_regular_file(fifo, 64 * 1024); }),
              HasSubstr("fifo.json: expected a regular file"));
  EXPECT_THAT(error_of([&] { read_regular_file("/dev/zero", 64 * 1024); }),
              HasSubstr("/dev/zero: expected a regular file"));
  EXPECT_THAT(error_of([&] { read_regular_file(text, 1024); }), "<no error>");
  const auto big = dir.write("big.json", std::string(64 * 1024 + 1, ' '));
  EXPECT_THAT(error_of([&] { read_regular_file(big, 64 * 1024); }),
              HasSubstr("big.json: expected a file of at most 64 KiB, it has 65537 bytes"));
}

}  // namespace
}  // namespace otaform::config
