#include "tools/demo.hpp"

#include <fstream>
#include <iostream>

#include "host/io/sequence.hpp"
#include "tools/baseline/sgbm.hpp"
#include "tools/eval/evaluate.hpp"
#include "tools/progress.hpp"
#include "tools/synth/sequence_writer.hpp"

namespace thinobs::cli {
namespace fs = std::filesystem;

int run_demo(const fs::path& out) {
  // Until the detector lands, the demo shows the pipeline around it: a
  // generated sequence with ground truth, the SGBM baseline, its scores.
  const fs::path seq_dir = out / "sequence", run_dir = out / "sgbm";
  synth::SynthOptions o;
  o.scene = "cable";
  o.seed = 7;
  o.frames = 40;
  o.variant.speed = 0.5;
  o.variant.thickness_mm = 5;
  o.variant.contrast = synth::Contrast::dark;
  std::cout << "Rendering a 640x480 stereo sequence: a robot driving at a 5 mm cable ...\n";
  synth::write_sequence(o, seq_dir, progress_line("  synth"));

  std::cout << "Running the SGBM baseline ...\n";
  const Sequence seq = Sequence::open(seq_dir);
  baseline::SgbmOptions so;
  so.overlay = true;
  baseline::run_sgbm(seq, run_dir, so, progress_line("  sgbm"));

  std::cout << "Scoring (EVAL.md) ...\n";
  const eval::SequenceScore score = eval::evaluate_run(seq_dir, run_dir);
  const nlohmann::json j = eval::to_json(score);
  std::ofstream(out / "sgbm_eval.json") << j.dump(2) << "\n";
  eval::plot(out / "sgbm_curves.png", {{"SGBM", j}}, "thinobs demo: SGBM on a generated cable sequence");
  std::cout << eval::table({{"sgbm on " + score.name, j}}) << "\n";
  std::cout << "Sequence:  " << seq_dir.string() << "\n"
            << "Overlays:  " << (run_dir / "overlay").string() << "\n"
            << "Scores:    " << (out / "sgbm_eval.json").string() << "\n"
            << "Plot:      " << (out / "sgbm_curves.png").string() << "\n";
  return 0;
}

}  // namespace thinobs::cli
