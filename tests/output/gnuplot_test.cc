/// Text from a scenario (run labels, sweep labels, paths) reaches gnuplot scripts: it must be
/// drawn as text, never run. Needs gnuplot (tools/setup.sh installs it).

#include "output/gnuplot.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "output/plots.h"
#include "test_files.h"

namespace otaform::output {
namespace {

namespace fs = std::filesystem;
using testing::slurp;

fs::path gnuplot_dir(const std::string& name) { return testing::temp_dir("gnuplot_" + name); }

/// Hostile texts, each of which would run `touch MARKER` (or break the script) if gnuplot took
/// it as anything but text.
std::vector<std::string> hostile(const fs::path& marker) {
  const std::string m = marker.string();
  return {
      "x`touch " + m + "`",
      "\"; system(\"touch " + m + "\"); \"",
      "'; system('touch " + m + "'); '",
      "a\nsystem('touch " + m + "')\n",
      "@cmd `touch " + m + "` \\\" \\",
      "$(touch " + m + ") EOD\nEOD\nsystem('touch " + m + "')",
  };
}

std::string printable(std::string s) {
  for (char& c : s) {
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  }
  return s;
}

TEST(GnuplotQuote, HostileTextIsPrintedLiterallyAndRunsNothing) {
  ASSERT_TRUE(have_gnuplot()) << "gnuplot is not installed (tools/setup.sh installs it)";
  const fs::path dir = gnuplot_dir("quote");
  const fs::path marker = dir / "PWNED";
  int k = 0;
  for (const std::string& text : hostile(marker)) {
    const fs::path printed = dir / ("printed" + std::to_string(k) + ".txt");
    const std::string script =
        "set print " + gnuplot_quote(printed.string()) + "\nprint " + gnuplot_quote(text) + "\n";

    EXPECT_EQ(run_gnuplot_script(dir / ("q" + std::to_string(k++) + ".gp"), script), "") << text;

    EXPECT_FALSE(fs::exists(marker)) << "gnuplot ran a command from: " << text;
    EXPECT_EQ(slurp(printed), printable(text) + "\n");
  }
}

TEST(GnuplotScript, APathWithShellCharactersIsNotAShellCommand) {
  ASSERT_TRUE(have_gnuplot());
  const fs::path base = gnuplot_dir("path");
  const fs::path marker = base / "PWNED";
  const fs::path dir = base / ("x $(touch " + marker.string() + ") `touch " + marker.string() +
                               "` ; touch " + marker.string());
  fs::create_directories(dir);
  const fs::path printed = base / "ok.txt";

  EXPECT_EQ(run_gnuplot_script(dir / "a.gp",
                               "set print " + gnuplot_quote(printed.string()) + "\nprint 'ok'\n"),
            "");

  EXPECT_FALSE(fs::exists(marker));
  EXPECT_EQ(slurp(printed), "ok\n");
}

TEST(GnuplotScript, AFailingScriptSaysSo) {
  ASSERT_TRUE(have_gnuplot());
  const fs::path dir = gnuplot_dir("fail");

  const std::string err = run_gnuplot_script(dir / "bad.gp", "this is not gnuplot\n");

  EXPECT_NE(err.find("gnuplot failed on"), std::string::npos) << err;
  EXPECT_NE(err.find("bad.gp"), std::string::npos) << err;
}

/// A script drawing one PNG of 1000 x 650 pixels (some 40 kB) to `png`.
std::string png_script(const fs::path& png) {
  return "set terminal pngcairo size 1000,650\nset output " + gnuplot_quote(png.string()) +
         "\nplot sin(x)\n";
}

TEST(GnuplotScript, AFigureCutShortIsAFailureThoughGnuplotExitsZero) {
  ASSERT_TRUE(have_gnuplot());
  const fs::path dir = gnuplot_dir("cut");
  const fs::path png = dir / "mse.png";
  std::string err;
  {
    // gnuplot inherits the limit: its PNG is cut at 4 kB (as on a full disk) and it exits 0.
    const testing::FileSizeLimit limit(4096);
    err = run_gnuplot_script(dir / "mse.gp", png_script(png));
  }

  EXPECT_NE(err.find(png.string()), std::string::npos) << err;
  EXPECT_NE(err.find("cut short"), std::string::npos) << err;
  EXPECT_NE(err.find("IEND"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(png)) << "a cut-off figure is left where the figure goes";
}

TEST(GnuplotScript, AFigureNamedButNeverDrawnIsAFailure) {
  ASSERT_TRUE(have_gnuplot());
  const fs::path dir = gnuplot_dir("never_drawn");
  const fs::path png = dir / "tau1.png";
  ASSERT_EQ(run_gnuplot_script(dir / "tau1.gp", png_script(png)), "");
  ASSERT_EQ(broken_figure(png), "");
  // This one names the figure but never draws it: gnuplot leaves 0 bytes there and exits 0.
  const std::string err = run_gnuplot_script(
      dir / "tau1.gp", "set terminal pngcairo\nset output " + gnuplot_quote(png.string()) + "\n");
  EXPECT_NE(err.find(png.string() + " is empty"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(png));
}

TEST(GnuplotScript, TheFiguresOfAScriptAreItsSetOutputLines) {
  const std::string text = "set terminal pngcairo\nset output " +
                           gnuplot_quote("/a/it's here.png") + "\nplot x\n  set output " +
                           gnuplot_quote("/b/c.png") + "\nset print 'x.txt'\n";
  EXPECT_EQ(script_outputs(text), (std::vector<fs::path>{"/a/it's here.png", "/b/c.png"}));
}

TEST(GnuplotScript, AWholePngEndsWithItsIendChunk) {
  const fs::path dir = gnuplot_dir("iend");
  const std::string iend("\0\0\0\0IEND\xae\x42\x60\x82", 12);
  std::ofstream(dir / "whole.png", std::ios::binary) << "\x89PNG\r\n\x1a\n" << iend;
  std::ofstream(dir / "cut.png", std::ios::binary) << "\x89PNG\r\n\x1a\n" << iend.substr(0, 10);
  std::ofstream(dir / "empty.png", std::ios::binary);

  EXPECT_EQ(broken_figure(dir / "whole.png"), "");
  EXPECT_NE(broken_figure(dir / "cut.png").find("18 bytes"), std::string::npos)
      << broken_figure(dir / "cut.png");
  EXPECT_NE(broken_figure(dir / "empty.png").find("empty"), std::string::npos);
  EXPECT_NE(broken_figure(dir / "missing.png").find("not written"), std::string::npos);
}

TEST(Plots, HostileRunLabelsAreDrawnAsText) {
  ASSERT_TRUE(have_gnuplot());
  const fs::path dir = gnuplot_dir("plots");
  const fs::path marker = dir / "PWNED";
  std::vector<PlottedRun> runs;
  int k = 0;
  for (const std::string& label : hostile(marker)) {
    const std::string slug = "run" + std::to_string(k++);
    fs::create_directories(dir / slug);
    std::ofstream(dir / slug / "rounds.csv") << "k,t,mse\n0,0,4\n1,0.1,2\n2,0.2,1\n";
    std::ofstream(dir / slug / "agents.csv")
        << "k,t,agent,x,y,heading,ref_x,ref_y,shifted_x,shifted_y\n"
        << "0,0,0,0,0,0,0,0,0,0\n0,0,1,1,1,0,0,0,1,1\n1,0.1,0,0.5,0.5,0,0,0,0.5,0.5\n"
        << "1,0.1,1,0.6,0.6,0,0,0,0.6,0.6\n";
    runs.push_back({label, slug});
  }

  EXPECT_EQ(plot_all(dir, runs), "");

  EXPECT_FALSE(fs::exists(marker));
  EXPECT_TRUE(fs::exists(dir / "mse.png"));
  for (const PlottedRun& run : runs) EXPECT_TRUE(fs::exists(dir / run.slug / "trajectories.png"));
}

}  // namespace
}  // namespace otaform::output
