// The `thinobs` command line: a thin shell over the library and the tools.
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>

#include "host/build_config.hpp"
#include "host/io/sensor_yaml.hpp"
#include "host/io/sequence.hpp"
#include "host/pipeline/config.hpp"
#include "host/report.hpp"
#include "kernels/backend.hpp"
#include "simd/backend.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/console.hpp"
#include "tools/demo.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/import_middlebury.hpp"
#include "tools/live.hpp"
#include "tools/progress.hpp"
#include "tools/run.hpp"
#if THINOBS_CLI_WITH_ROS
#include "tools/ros/bag.hpp"
#endif
#include "tools/synth_cli.hpp"

namespace fs = std::filesystem;
using namespace thinobs;

namespace {

int eval_command(const std::vector<std::string>& args, bool set, const std::string& json_file, const std::string& plot_file) {
  if (args.size() != 2) throw CLI::ValidationError("eval", "expected SEQ RUN (or --set SEQS RUNS)");
  std::vector<std::pair<std::string, nlohmann::json>> rows;
  nlohmann::json out;
  if (set) {
    const eval::SetScore s = eval::evaluate_set(args[0], args[1]);
    out = eval::to_json(s);
    for (const auto& q : s.sequences) rows.emplace_back(q.name, out["sequences"][q.name]);
    rows.emplace_back("SET (pooled)", out["set"]);
  } else {
    const eval::SequenceScore s = eval::evaluate_run(args[0], args[1]);
    out = eval::to_json(s);
    rows.emplace_back(s.name, out);
  }
  std::cout << eval::table(rows);
  if (!json_file.empty()) std::ofstream(json_file) << out.dump(2) << "\n";
  if (!plot_file.empty())
    eval::plot(plot_file, {{fs::path(args[1]).filename().string(), set ? out["set"] : out}},
               "thinobs eval: " + fs::path(args[1]).filename().string());
  return 0;
}

// `thinobs --version`: what a bug report needs to name the build.
std::string version_text() {
  std::string sets;
  for (const std::string& s : simd_instruction_sets()) sets += (sets.empty() ? "" : ", ") + s;
  return std::string("thinobs ") + THINOBS_VERSION + " (commit " + THINOBS_GIT_COMMIT + ")\nsimd: " +
         simd_instruction_sets().front() + " (this CPU runs: " + sets + ")\nopencl: " +
         (THINOBS_WITH_OPENCL ? "built in" : "not built") + "\nopenmp: " + (THINOBS_WITH_OPENMP ? "built in" : "not built");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"thinobs: thin-obstacle detection for mobile robots (wires, cables, branches)"};
  app.name("thinobs");
  app.set_version_flag("--version", version_text());
  app.require_subcommand(1);

  // synth
  cli::SynthArgs synth_args;
  auto* synth_cmd = cli::add_synth_command(app, synth_args);

  // eval
  auto* eval_cmd = app.add_subcommand("eval", "score a run against a sequence's ground truth (EVAL.md)");
  std::vector<std::string> eval_args;
  bool eval_set = false;
  std::string json_file, plot_file;
  eval_cmd->add_option("paths", eval_args, "SEQ RUN, or with --set: SEQS RUNS (folders of same-named folders)")->required();
  eval_cmd->add_flag("--set", eval_set, "score every sequence of a folder and pool them");
  eval_cmd->add_option("--json", json_file, "write the scores as JSON (EVAL.md section 7)");
  eval_cmd->add_option("--plot", plot_file, "draw the PR and completeness curves into a PNG");

  // sgbm
  auto* sgbm_cmd = app.add_subcommand("sgbm", "run the OpenCV StereoSGBM baseline on a sequence");
  std::string sgbm_seq, sgbm_out, sgbm_mode = "sgbm", volume_file;
  bool overlay = false;
  sgbm_cmd->add_option("SEQ", sgbm_seq, "sequence folder")->required();
  sgbm_cmd->add_option("-o,--out", sgbm_out, "results folder")->required();
  sgbm_cmd->add_option("--sgbm-mode", sgbm_mode, "sgbm (the paper's MODE_SGBM) or 3way (MODE_SGBM_3WAY, faster)")
      ->check(CLI::IsMember({"sgbm", "3way"}));
  sgbm_cmd->add_flag("--overlay", overlay, "write overlay pictures");
  sgbm_cmd->add_option("--volume", volume_file, "volume S (volume.yaml); default: the sequence's gt/volume.yaml");

  // import-middlebury
  auto* mb_cmd = app.add_subcommand("import-middlebury", "make a one-frame sequence of a Middlebury stereo pair");
  std::string mb_dir, mb_out;
  MiddleburyImport mb;
  mb_cmd->add_option("DIR", mb_dir, "folder with *L.*, *R.* and *GT.png")->required();
  mb_cmd->add_option("-o,--out", mb_out, "sequence folder to write")->required();
  mb_cmd->add_option("--focal", mb.focal_px, "focal length [px]");
  mb_cmd->add_option("--baseline", mb.baseline_m, "baseline [m]");

  // run
  auto* run_cmd = app.add_subcommand("run", "run the thin-obstacle detector on a sequence");
  std::string run_seq, run_out, run_mode, run_backend, run_device, run_config;
  bool run_overlay = false, run_cloud = false;
  std::string run_outputs = "obstacle,edges,dense", run_dense = "gt", run_video, run_calib;
  run_cmd->add_option("SEQ", run_seq, "sequence folder")->required();
  run_cmd->add_option("-o,--out", run_out, "results folder")->required();
  run_cmd->add_option("--mode", run_mode, "stereo or mono")->check(CLI::IsMember({"stereo", "mono"}));
  run_cmd->add_option("--backend", run_backend, "data-parallel backend: simd (default), ref or opencl")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(kBackendNames), std::end(kBackendNames))));
  run_cmd->add_option("--device", run_device,
                      "OpenCL device for --backend opencl: P:D or a part of its name (see `thinobs devices`); default: $" +
                          std::string(kDeviceVariable) + ", else the first GPU, else the first device");
  run_cmd->add_option("--outputs", run_outputs,
                      "per-frame files, comma-separated: obstacle, edges, dense, overlay, cloud (frames.csv and "
                      "summary.json always)")
      ->capture_default_str();
  run_cmd->add_option("--dense", run_dense, "frames with dense disparity and sigma maps: all, gt (those with ground truth) or none")
      ->check(CLI::IsMember({"all", "gt", "none"}))
      ->capture_default_str();
  run_cmd->add_flag("--overlay", run_overlay, "write overlay pictures (adds overlay to --outputs)");
  run_cmd->add_option("--video", run_video, "write the overlays as a video (FILE.mp4)");
  run_cmd->add_option("--calib", run_calib,
                      "camera calibration replacing the sequence's sensor.yaml files: Kalibr camchain YAML or OpenCV "
                      "FileStorage (K1 D1 K2 D2 R T)");
  run_cmd->add_flag("--cloud", run_cloud, "write PLY point clouds of the edges with depth (adds cloud to --outputs)");
  run_cmd->add_option("--config", run_config, "YAML configuration (see `thinobs config`); the options above override it");

  // live
  auto* live_cmd = app.add_subcommand("live", "run the detector on cameras or video files (cv::VideoCapture), printing alarms");
  cli::LiveOptions live;
  std::string live_config, live_backend;
  live_cmd->add_option("--left", live.left, "left camera: a device number (0, 1, ...) or a video file")->required();
  live_cmd->add_option("--right", live.right, "right camera: a device number or a video file");
  live_cmd->add_flag("--side-by-side", live.side_by_side, "--left holds both views side by side (one-device stereo cameras)");
  live_cmd->add_option("--calib", live.calibration, "calibration: Kalibr camchain YAML or OpenCV FileStorage")->required();
  live_cmd->add_option("--config", live_config, "YAML configuration (see `thinobs config`)");
  live_cmd->add_option("--backend", live_backend, "data-parallel backend: simd (default), ref or opencl")
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(kBackendNames), std::end(kBackendNames))));
  live_cmd->add_flag("--display", live.display, "show the overlay in a window (where there is a display)");
  live_cmd->add_option("-o,--out", live.out, "also write frames.csv, obstacle masks and edge lists here");
  live_cmd->add_option("--fps", live.fps, "a video file's frame rate for its timestamps (default: the file's own)");
  live_cmd->add_option("--max-frames", live.max_frames, "stop after this many frames (default: when the input ends, or Ctrl-C)");

#if THINOBS_CLI_WITH_ROS
  // bag
  auto* bag_cmd = app.add_subcommand("bag", "sequences as ROS 1 bags and back");
  bag_cmd->require_subcommand(1);
  auto* bag_export = bag_cmd->add_subcommand("export", "write a sequence as a bag (images with camera_info, imu0, odom0, sonar Ranges, tf_static, ground truth; docs/ROS.md)");
  auto* bag_import = bag_cmd->add_subcommand("import", "write a sequence (docs/DATA.md) from a bag");
  std::string bag_in, bag_out, bag_sensors;
  ros1::BagTopics topics;
  bag_export->add_option("SEQ", bag_in, "sequence folder")->required();
  bag_export->add_option("-o,--out", bag_out, "bag to write")->required();
  bag_import->add_option("BAG", bag_in, "bag to read")->required();
  bag_import->add_option("-o,--out", bag_out, "sequence folder to write")->required();
  bag_import->add_option("--sensors", bag_sensors, "a EuRoC mav0/ folder whose cam0, cam1 and imu0 sensor.yaml are copied");
  for (CLI::App* c : {bag_export, bag_import}) {
    c->add_option("--left", topics.left, "left camera's topic")->capture_default_str();
    c->add_option("--right", topics.right, "right camera's topic")->capture_default_str();
    c->add_option("--imu", topics.imu, "IMU's topic")->capture_default_str();
    c->add_option("--odom", topics.odometry, "odometry's topic")->capture_default_str();
  }
#endif

  auto* devices_cmd = app.add_subcommand("devices", "list the OpenCL devices that --device can name");

  auto* config_cmd = app.add_subcommand("config", "print the detector's configuration file with every default");

  // demo
  auto* demo_cmd = app.add_subcommand("demo", "render a short scene, run the baseline on it, score it, draw pictures");
  std::string demo_out = "thinobs-demo";
  demo_cmd->add_option("-o,--out", demo_out, "output folder");

  if (argc == 1) {  // no command: the help, not an error
    std::cout << app.help();
    return 0;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*synth_cmd) return cli::synth_command(synth_args);
    if (*eval_cmd) return eval_command(eval_args, eval_set, json_file, plot_file);
    if (*sgbm_cmd) {
      const Sequence seq = Sequence::open(sgbm_seq, stderr_reporter());
      baseline::SgbmOptions o;
      o.three_way = sgbm_mode == "3way";
      o.overlay = overlay;
      if (!volume_file.empty()) o.volume = yaml::read_volume(volume_file);
      const int n = baseline::run_sgbm(seq, sgbm_out, o, cli::progress_line("sgbm"));
      std::cerr << "wrote " << n << " frames to " << sgbm_out << "\n";
      return 0;
    }
    if (*mb_cmd) {
      MiddleburyImport found = find_middlebury(mb_dir);
      found.focal_px = mb.focal_px;
      found.baseline_m = mb.baseline_m;
      import_middlebury(found, mb_out);
      std::cerr << "wrote a one-frame sequence to " << mb_out << "\n";
      return 0;
    }
    if (*run_cmd) {
      cli::RunOptions o;
      if (!run_config.empty()) o.volume_from_config = load_config(run_config, o.config);  // before any work
      if (!run_mode.empty()) o.config.mode = run_mode == "mono" ? Mode::mono : Mode::stereo;
      if (!run_backend.empty()) o.config.backend = run_backend;
      if (!run_device.empty()) {
        if (o.config.backend != "opencl")
          throw CLI::ValidationError("--device", "names an OpenCL device: it needs --backend opencl (or backend: opencl in --config)");
        o.config.opencl_device = run_device;
      }
      try {
        o.outputs = OutputChoice::parse(run_outputs, parse_dense(run_dense));
      } catch (const std::invalid_argument& e) {
        throw CLI::ValidationError("--outputs", e.what());
      }
      o.outputs.overlay |= run_overlay;
      o.outputs.cloud |= run_cloud;
      o.outputs.video = run_video;
      const Sequence seq = Sequence::open(run_seq, stderr_reporter(), run_calib);
      const int n = cli::run_detector(seq, run_out, o, cli::progress_line("run"));
      std::cerr << "wrote " << n << " frames to " << run_out << "\n";
      return 0;
    }
    if (*live_cmd) {
      if (!live_config.empty()) load_config(live_config, live.config);  // before any work
      if (!live_backend.empty()) live.config.backend = live_backend;
      const int n = cli::run_live(live, stderr_reporter());
      std::cerr << "processed " << n << " frames\n";
      return 0;
    }
#if THINOBS_CLI_WITH_ROS
    if (*bag_export) {
      const int n = ros1::export_bag(Sequence::open(bag_in, stderr_reporter()), bag_out, topics);
      std::cerr << "wrote " << n << " messages to " << bag_out << "\n";
      return 0;
    }
    if (*bag_import) {
      const int n = ros1::import_bag(bag_in, bag_out, topics, bag_sensors, stderr_reporter());
      std::cerr << "wrote a sequence of " << n << " frames to " << bag_out << "\n";
      return 0;
    }
#endif
    if (*devices_cmd) {
#if THINOBS_WITH_OPENCL
      const std::vector<std::string> devices = describe_opencl_devices();
      if (devices.empty()) std::cout << "no OpenCL device (is an OpenCL driver such as pocl-opencl-icd installed?)\n";
      for (const std::string& d : devices) std::cout << d << "\n";
#else
      std::cout << "no OpenCL: this thinobs is built without it (THINOBS_WITH_OPENCL=OFF)\n";
#endif
      return 0;
    }
    if (*config_cmd) {
      std::cout << config_yaml(DetectorConfig{});
      return 0;
    }
    if (*demo_cmd) return cli::run_demo(demo_out);
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const InputError& e) {
    std::cerr << "thinobs: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "thinobs: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
