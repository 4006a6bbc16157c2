// What `thinobs run` writes (docs/DATA.md, "Results of a run"): the edge
// lists, dense maps at the chosen frames, PLY clouds, and the choice itself.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <zip.h>

#include <opencv2/videoio.hpp>

#include "fixtures.hpp"
#include "host/io/csv.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/io/edge_list.hpp"
#include "tools/io/pfm.hpp"
#include "tools/io/point_cloud.hpp"
#include "tools/io/results.hpp"
#include "tools/run.hpp"

using namespace thinobs;
namespace fs = std::filesystem;

namespace {

// A strict reader of what write_ply writes: the header line by line, then
// exactly the vertex count's 20-byte records and nothing more.
std::vector<CloudPoint> read_ply_strictly(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  const std::vector<std::string> expected{"ply", "format binary_little_endian 1.0"};
  for (const std::string& e : expected) {
    std::getline(in, line);
    if (line != e) throw std::runtime_error(file.string() + ": '" + line + "' where '" + e + "'");
  }
  std::size_t count = 0;
  std::vector<std::string> properties;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "comment") continue;
    if (word == "element") {
      std::string name;
      words >> name >> count;
      if (name != "vertex") throw std::runtime_error("element " + name);
    } else if (word == "property") {
      std::string type, name;
      words >> type >> name;
      properties.push_back(type + " " + name);
    } else {
      throw std::runtime_error("header line '" + line + "'");
    }
  }
  const std::vector<std::string> want{"float x",     "float y",      "float z",     "float sigma",
                                      "uchar red",   "uchar green",  "uchar blue",  "uchar obstacle"};
  if (properties != want) throw std::runtime_error("properties differ");
  std::vector<CloudPoint> points(count);
  for (CloudPoint& p : points) {
    char record[20];
    if (!in.read(record, sizeof record)) throw std::runtime_error("short: fewer records than the count");
    float v[4];
    std::memcpy(v, record, sizeof v);
    p.x = v[0], p.y = v[1], p.z = v[2], p.sigma = v[3];
    p.red = static_cast<std::uint8_t>(record[16]), p.green = static_cast<std::uint8_t>(record[17]);
    p.blue = static_cast<std::uint8_t>(record[18]), p.obstacle = record[19] != 0;
  }
  if (in.peek() != EOF) throw std::runtime_error("bytes after the last record");
  return points;
}

}  // namespace

TEST(EdgeList, ReadsBackWhatWasWrittenToItsPrecision) {
  std::vector<DetectedEdge> edges(3);
  edges[0] = {12, 7, 12.3f, 7.1f, 1, 0, 0.5, 0.02, 4, false};
  edges[1] = {639, 479, 639.f, 479.f, 0, 1, 2.25, 0.5, 300, true};
  edges[2] = {0, 0, 0, 0, 0, 0, 0, 1.5, 1, false};  // no depth yet
  const fs::path file = test::scratch("edge_list") / "1.npz";
  write_edge_list(file, 123456789012345678, edges, 50.0);
  const EdgeList list = read_edge_list(file);
  EXPECT_EQ(list.t, 123456789012345678);
  EXPECT_EQ(list.disparity_per_inverse_depth, 50.0);
  ASSERT_EQ(list.edges.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(list.edges[i].x, edges[i].x);
    EXPECT_EQ(list.edges[i].y, edges[i].y);
    EXPECT_NEAR(list.edges[i].inverse_depth, edges[i].rho, edges[i].rho / 2048);  // float16
    EXPECT_NEAR(list.edges[i].sigma, edges[i].sigma, edges[i].sigma / 64);       // 5 mantissa bits
    EXPECT_EQ(list.edges[i].obstacle, edges[i].obstacle);
  }
  EXPECT_EQ(list.edges[1].frames, 255) << "saturated";
  EXPECT_EQ(list.edges[2].inverse_depth, 0.0f);
}

TEST(EdgeList, AnArchiveWithoutAColumnOrWithAnotherTypeIsNamed) {
  const fs::path dir = test::scratch("edge_list_bad");
  const fs::path file = dir / "1.npz";
  write_edge_list(file, 1, std::vector<DetectedEdge>(2), 50.0);
  int error = 0;
  zip_t* z = zip_open(file.c_str(), 0, &error);
  ASSERT_NE(z, nullptr);
  zip_delete(z, zip_name_locate(z, "sigma.npy", 0));
  zip_close(z);
  try {
    read_edge_list(file);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": no column sigma");
  }
  std::ofstream(dir / "2.npz") << "not a zip";
  EXPECT_THROW(read_edge_list(dir / "2.npz"), InputError);
}

TEST(PointCloud, AStrictReaderReadsEveryPoint) {
  std::vector<CloudPoint> points(5);
  for (int i = 0; i < 5; ++i) points[i] = {float(i), -float(i), 1.5f + i, 0.01f * i, 10, 20, 30, i == 2};
  const fs::path file = test::scratch("ply") / "c.ply";
  write_ply(file, points);
  const std::vector<CloudPoint> back = read_ply_strictly(file);
  ASSERT_EQ(back.size(), 5u);
  EXPECT_EQ(back[3].z, 4.5f);
  EXPECT_TRUE(back[2].obstacle);
  EXPECT_FALSE(back[1].obstacle);
  write_ply(file, {});
  EXPECT_TRUE(read_ply_strictly(file).empty());
}

TEST(Outputs, AnUnknownOutputIsNamed) {
  EXPECT_TRUE(OutputChoice::parse("edges,cloud", OutputChoice::Dense::all).cloud);
  EXPECT_EQ(OutputChoice::parse("edges", OutputChoice::Dense::all).dense, OutputChoice::Dense::none);
  try {
    OutputChoice::parse("edges,disparity", OutputChoice::Dense::all);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'disparity'"), std::string::npos);
  }
}

// By default the dense maps are written only where the sequence has ground
// truth, an edge list at every frame with one row per edge, and the scores
// equal those of a run that writes every map.
TEST(Outputs, DenseMapsOnlyAtGroundTruthFramesAndTheScoresAsWithAll) {
  synth::SynthOptions o;
  o.scene = "cable";
  o.seed = 5;
  o.width = 320, o.height = 240, o.frames = 12, o.gt_every = 4;
  const fs::path seq_dir = test::generated(o, "cable_12_320x240_5_gt4");
  const Sequence seq = Sequence::open(seq_dir);
  const fs::path base = test::scratch("outputs");
  cli::RunOptions defaults;
  defaults.report = {};
  defaults.outputs.cloud = true;
  cli::run_detector(seq, base / "default", defaults);
  cli::RunOptions all = defaults;
  all.outputs.dense = OutputChoice::Dense::all;
  cli::run_detector(seq, base / "all", all);

  const ResultFiles files{base / "default"};
  const auto rows = csv::read_result_frames(files.frames_csv(), {});
  ASSERT_EQ(rows.size(), 12u);
  int dense = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(fs::exists(files.disparity(rows[i].t)), i % 4 == 0) << "frame " << i;
    EXPECT_EQ(fs::exists(files.sigma(rows[i].t)), i % 4 == 0) << "frame " << i;
    dense += fs::exists(files.disparity(rows[i].t));
    const EdgeList list = read_edge_list(files.edges(rows[i].t));
    EXPECT_EQ(static_cast<int>(list.edges.size()), rows[i].n_edges) << "frame " << i;
    int obstacles = 0;
    for (const EdgeRecord& e : list.edges) obstacles += e.obstacle;
    EXPECT_EQ(obstacles, rows[i].n_obstacle_edges) << "frame " << i;
    // The cloud: the edges with a usable depth, as the dense map has them.
    const std::vector<CloudPoint> cloud = read_ply_strictly(files.cloud(rows[i].t));
    const cv::Mat disparity = pfm::read(ResultFiles{base / "all"}.disparity(rows[i].t));
    EXPECT_EQ(static_cast<int>(cloud.size()), cv::countNonZero(disparity == disparity)) << "frame " << i;
    EXPECT_EQ(read_ply_strictly(files.cloud_world(rows[i].t)).size(), cloud.size()) << "frame " << i;
  }
  EXPECT_EQ(dense, 3);
  const nlohmann::json a = eval::to_json(eval::evaluate_run(seq_dir, base / "default", {}));
  const nlohmann::json b = eval::to_json(eval::evaluate_run(seq_dir, base / "all", {}));
  EXPECT_EQ(a.dump(), b.dump());
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(base / "default" / "summary.json"));
  EXPECT_EQ(summary["cloud_world_frame"], "ground truth");
  EXPECT_EQ(summary["samples"]["imu"]["dropped"], 0);
}

// --video: the overlays as an mp4 that OpenCV reads back, one picture per frame.
TEST(Outputs, TheVideoHoldsOneFramePerFrame) {
  const Sequence seq = Sequence::open(test::generated("cable", 12));
  const fs::path run = test::scratch("video");
  cli::RunOptions o;
  o.report = {};
  o.outputs = OutputChoice::parse("", OutputChoice::Dense::none);
  o.outputs.video = run / "overlay.mp4";
  const int written = cli::run_detector(seq, run / "run", o);
  cv::VideoCapture video((run / "overlay.mp4").string());
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat picture;
  while (video.read(picture)) {
    EXPECT_EQ(picture.cols, seq.geometry().width);
    EXPECT_EQ(picture.rows, seq.geometry().height);
    ++frames;
  }
  EXPECT_EQ(frames, written);
  EXPECT_EQ(written, 12);
  EXPECT_FALSE(fs::exists(run / "run" / "overlay")) << "the pictures go into the video only";
}

TEST(Outputs, AVideoThatCannotBeWrittenStopsBeforeAnyWork) {
  const Sequence seq = Sequence::open(test::generated("cable", 12));
  const fs::path run = test::scratch("video_bad");
  cli::RunOptions o;
  o.report = {};
  o.outputs.video = run / "no_such_folder" / "overlay.mp4";
  try {
    cli::run_detector(seq, run / "run", o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlay.mp4: cannot write the video"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(run / "run" / "frames.csv"));
}
