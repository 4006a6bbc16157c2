#include <gtest/gtest.h>

#include <fstream>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "tools/io/results.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

// With obstacle/ unwritable mid-run, frames.csv once listed every frame while
// the masks were missing. A failed write now stops the run, naming the file,
// and what was written before stays valid: frames.csv lists only whole frames.
TEST(ResultsWriter, AFailedWriteStopsAndFramesCsvListsOnlyWholeFrames) {
  const fs::path run = test::scratch("results_unwritable");
  const cv::Mat1f none(24, 32, std::numeric_limits<float>::quiet_NaN());
  const cv::Mat1b mask(24, 32, uchar(0));
  ResultsWriter w(run);
  ResultFrame r;
  r.t = 1000;
  w.write(r, none, none, mask, {});
  // A file where the folder was: no write into it succeeds, whoever runs the test.
  fs::remove_all(run / "obstacle");
  std::ofstream(run / "obstacle") << "not a folder";
  r.t = 2000;
  try {
    w.write(r, none, none, mask, {});
    ADD_FAILURE() << "a mask that could not be written was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((run / "obstacle" / "2000.png").string() + ": cannot write"), std::string::npos)
        << e.what();
  }
  std::vector<std::string> said;
  const auto rows = csv::read_result_frames(run / "frames.csv", [&](Severity, const std::string& m) { said.push_back(m); });
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].t, 1000);
  EXPECT_TRUE(said.empty());
}

TEST(ResultsWriter, AResultsFolderThatCannotBeMadeIsNamed) {
  const fs::path base = test::scratch("results_blocked");
  std::ofstream(base / "file") << "x";
  try {
    ResultsWriter w(base / "file" / "run");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create the results folder"), std::string::npos) << e.what();
  }
}
