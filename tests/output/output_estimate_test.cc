#include "output/output_estimate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "output/mcap_writer.h"

namespace otaform::output {
namespace {

namespace fs = std::filesystem;

core::RunSpec run_of(int n, core::TopologyKind kind) {
  core::RunSpec run;
  run.slug = "r";
  run.agents.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    run.agents[static_cast<std::size_t>(i)].id = i;
    run.agents[static_cast<std::size_t>(i)].position = core::Vec2(i % 64, i / 64);
  }
  run.timing.horizon = 1.0;
  run.channel.topology.kind = kind;
  run.channel.topology.edge_probability = 0.5;
  run.channel.topology.radius = 1.5;
  return run;
}

TEST(OutputEstimate, SizesReadAsDecimalUnitsOfThreeDigits) {
  EXPECT_EQ(human_bytes(0), "0 B");
  EXPECT_EQ(human_bytes(999), "999 B");
  EXPECT_EQ(human_bytes(1000), "1 kB");
  EXPECT_EQ(human_bytes(204800), "205 kB");
  EXPECT_EQ(human_bytes(1.77e12), "1.77 TB");
  EXPECT_EQ(human_bytes(3e21), "3e+03 EB");
}

TEST(OutputEstimate, TheRefusalNamesTheDirectoryBothSizesAndTheWayOut) {
  OutputEstimate e;
  e.bytes = 2'000'000;
  EXPECT_EQ(space_error(e, 2'000'000, "/d"), "") << "exactly room enough fits";
  const std::string why = space_error(e, 1'000'000, "/d/out");
  EXPECT_NE(why.find("about 2 MB to /d/out"), std::string::npos) << why;
  EXPECT_NE(why.find("has 1 MB free"), std::string::npos) << why;
  EXPECT_NE(why.find("--no-space-check"), std::string::npos) << why;
}

TEST(OutputEstimate, LinksAreRoundZerosGraphOrTheKindsExpectationBeyondTheDrawnSize) {
  EXPECT_EQ(expected_links(run_of(10, core::TopologyKind::kComplete)), 90.0);
  EXPECT_EQ(expected_links(run_of(10, core::TopologyKind::kRing)), 10.0);
  const double drawn = expected_links(run_of(200, core::TopologyKind::kErdosRenyi));
  EXPECT_NEAR(drawn, 0.5 * 200 * 199, 4 * std::sqrt(0.25 * 200 * 199)) << "a draw of p = 0.5";
  EXPECT_NE(drawn, 0.5 * 200 * 199) << "drawn, not the expectation";
  const int big = static_cast<int>(kDrawnAgents) + 100;
  EXPECT_EQ(expected_links(run_of(big, core::TopologyKind::kErdosRenyi)), 0.5 * big * (big - 1.0));
  EXPECT_EQ(expected_links(run_of(big, core::TopologyKind::kRing)), big);
  // A 64-wide grid of unit spacing, radius 1.5: 8 neighbours inside, fewer on the border.
  const double grid = expected_links(run_of(256, core::TopologyKind::kGeometric));
  EXPECT_GT(grid, 5.0 * 256);
  EXPECT_LT(grid, 8.0 * 256);
}

TEST(OutputEstimate, GrowsWithAgentsRoundsAndTheRecording) {
  const std::uintmax_t small = estimate_run_bytes(run_of(10, core::TopologyKind::kRing), false);
  auto longer = run_of(10, core::TopologyKind::kRing);
  longer.timing.horizon = 10.0;
  // 101 instants against 11, a digit more in k.
  const double scaled = static_cast<double>(small) * 101.0 / 11.0;
  EXPECT_NEAR(static_cast<double>(estimate_run_bytes(longer, false)), scaled, 0.05 * scaled);
  EXPECT_GT(estimate_run_bytes(run_of(100, core::TopologyKind::kRing), false), 9 * small);
  EXPECT_GT(estimate_run_bytes(run_of(10, core::TopologyKind::kRing), true), 2 * small);
  core::Scenario two;
  two.runs = {run_of(10, core::TopologyKind::kRing), longer};
  const OutputEstimate e = estimate_output(two, false);
  EXPECT_EQ(e.bytes, small + estimate_run_bytes(longer, false));
  EXPECT_EQ(e.instants, 11u + 101u);
  EXPECT_NEAR(e.scenario_seconds, 11.0, 1e-9);
}

TEST(OutputEstimate, AChunkOfMessagesCostsTheOverheadsTheEstimateCounts) {
  const fs::path dir = fs::temp_directory_path() / ("otaform_estimate_" + std::to_string(getpid()));
  fs::create_directories(dir);
  // chunks[c]: messages of chunk c, all on one channel.
  const auto size_with = [&](const std::vector<int>& chunks, const std::string& name) {
    McapWriter w(dir / name, "test");
    const auto schema = w.add_schema("s", "jsonschema", "{}");
    const auto channel = w.add_channel(schema, "/t", "json");
    for (const int messages : chunks) {
      for (int i = 0; i < messages; ++i) w.write_message(channel, 1, "{\"a\":1}");
      w.flush();
    }
    w.close();
    return fs::file_size(dir / name);
  };
  EXPECT_EQ(size_with({3}, "three.mcap") - size_with({1}, "one.mcap"),
            2 * (McapWriter::kMessageOverhead + 7))
      << "two more messages in a chunk";
  EXPECT_EQ(size_with({1, 1}, "two.mcap") - size_with({1}, "one.mcap"),
            McapWriter::kMessageOverhead + 7 + McapWriter::kChannelInChunkOverhead +
                McapWriter::kChunkOverhead)
      << "a chunk more, of one message";
  fs::remove_all(dir);
}

TEST(OutputEstimate, FreeSpaceIsAskedOfTheNearestDirectoryThatExists) {
  const auto here = available_space(fs::temp_directory_path());
  ASSERT_TRUE(here.has_value());
  const auto deeper = available_space(fs::temp_directory_path() / "no" / "such" / "dir");
  ASSERT_TRUE(deeper.has_value());
  EXPECT_NEAR(static_cast<double>(*deeper), static_cast<double>(*here), 1e9);
}

}  // namespace
}  // namespace otaform::output
