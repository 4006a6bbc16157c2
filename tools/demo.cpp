#include "tools/console.hpp"
#include "tools/demo.hpp"

#include <fstream>
#include <iostream>

#include "host/io/sequence.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/progress.hpp"
#include "tools/run.hpp"
#include "tools/synth/sequence_writer.hpp"

namespace thinobs::cli {
namespace fs = std::filesystem;

int run_demo(const fs::path& out) {
  // A generated sequence with ground truth, the detector and the SGBM baseline
  // on it, both scored by EVAL.md and drawn in one plot.
  const fs::path seq_dir = out / "sequence", run_dir = out / "sgbm", det_dir = out / "thinobs";
  synth::SynthOptions o;
  o.scene = "cable";
  o.seed = 7;
  o.frames = 0;  // the scene's own: the whole approach, to 0.5-0.7 m from the cable
  o.variant.speed = 0.5;
  o.variant.thickness_mm = 5;
  o.variant.contrast = synth::Contrast::dark;
  std::cout << "Rendering a 640x480 stereo sequence: a robot driving at a 5 mm cable ...\n";
  synth::write_sequence(o, seq_dir, progress_line("  synth"));

  std::cout << "Running the SGBM baseline ...\n";
  const Sequence seq = Sequence::open(seq_dir, stderr_reporter());
  baseline::SgbmOptions so;
  so.overlay = true;
  baseline::run_sgbm(seq, run_dir, so, progress_line("  sgbm"));

  std::cout << "Running the thin-obstacle detector (stereo, simd backend) ...\n";
  RunOptions ro;
  ro.outputs.overlay = true;
  ro.outputs.video = out / "thinobs.mp4";
  run_detector(seq, det_dir, ro, progress_line("  thinobs"));

  std::cout << "Scoring (EVAL.md) ...\n";
  const nlohmann::json js = eval::to_json(eval::evaluate_run(seq_dir, run_dir));
  const nlohmann::json jd = eval::to_json(eval::evaluate_run(seq_dir, det_dir));
  std::ofstream(out / "sgbm_eval.json") << js.dump(2) << "\n";
  std::ofstream(out / "thinobs_eval.json") << jd.dump(2) << "\n";
  eval::plot(out / "curves.png", {{"thinobs", jd}, {"SGBM", js}}, "thinobs demo: a generated cable sequence");
  std::cout << eval::table({{"thinobs", jd}, {"sgbm", js}}) << "\n";
  std::cout << "Sequence:  " << seq_dir.string() << "\n"
            << "Overlays:  " << (det_dir / "overlay").string() << " (detector), " << (run_dir / "overlay").string()
            << " (SGBM)\n"
            << "Video:     " << (out / "thinobs.mp4").string() << " (detector)\n"
            << "Scores:    " << (out / "thinobs_eval.json").string() << ", " << (out / "sgbm_eval.json").string() << "\n"
            << "Plot:      " << (out / "curves.png").string() << "\n";
  return 0;
}

}  // namespace thinobs::cli
