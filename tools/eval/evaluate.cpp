#include "tools/eval/evaluate.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "host/io/csv.hpp"
#include "host/io/sequence.hpp"
#include "tools/io/pfm.hpp"
#include "tools/io/results.hpp"

namespace thinobs::eval {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

cv::Mat1f read_disparity(const fs::path& file, const cv::Size& size) {
  cv::Mat m = pfm::read(file);
  if (m.channels() != 1) throw InputError::at(file, 0, "expected a one-channel (Pf) disparity");
  if (m.size() != size)
    throw InputError::at(file, 0, "is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + ", ground truth is " +
                                      std::to_string(size.width) + "x" + std::to_string(size.height));
  return m;
}

cv::Mat1b read_mask(const fs::path& file, const cv::Size& size) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw InputError::at(file, 0, "cannot read mask");
  if (m.size() != size) throw InputError::at(file, 0, "mask size differs from the ground truth's");
  return m;
}

}  // namespace

SequenceScore evaluate_run(const fs::path& sequence, const fs::path& run, const Reporter& report) {
  const Sequence seq = Sequence::open(sequence, report);
  if (!seq.volume()) throw InputError::at(sequence / "gt" / "volume.yaml", 0, "missing: the volume S is needed to score");
  SequenceScore score;
  score.name = seq.name();
  const ResultFiles files{run};
  if (!fs::exists(files.frames_csv())) report.warning(files.frames_csv().string() + ": missing; every frame counts as no alarm");
  int scored = 0, missing = 0;
  fs::path first_missing;
  for (std::size_t i = 0; i < seq.frame_count(); ++i) {
    const Timestamp t = seq.timestamp(i);
    const fs::path gt_disp = seq.gt_disparity_file(t), gt_obs = seq.gt_obstacle_file(t);
    if (!fs::exists(gt_disp) || !fs::exists(gt_obs)) continue;  // only frames with ground truth are scored
    FrameInput in;
    in.gt_disparity = read_disparity(gt_disp, cv::Size(seq.geometry().width, seq.geometry().height));
    in.gt_obstacle = read_mask(gt_obs, in.gt_disparity.size());
    if (fs::exists(files.disparity(t))) in.disparity = read_disparity(files.disparity(t), in.gt_disparity.size());
    else if (missing++ == 0) first_missing = files.disparity(t);
    if (fs::exists(files.obstacle(t))) in.labels = read_mask(files.obstacle(t), in.gt_disparity.size());
    else if (missing++ == 0) first_missing = files.obstacle(t);
    score_frame(in, seq.geometry(), *seq.volume(), score.pixels);
    ++scored;
  }
  // A run that lost files must not read as a detector that saw nothing.
  if (missing > 0)
    report.warning(run.string() + ": " + std::to_string(missing) + " disparity or obstacle files of the " + std::to_string(scored) +
           " frames with ground truth are missing (the first: " + first_missing.string() +
           "); they are scored as predicting nothing");
  if (!seq.gt_frames().empty()) {
    score.has_alarm_truth = true;
    const auto run_frames =
        fs::exists(files.frames_csv()) ? csv::read_result_frames(files.frames_csv(), report) : std::vector<ResultFrame>{};
    score.alarms = score_alarms(seq.gt_frames(), run_frames, *seq.volume());
  }
  return score;
}

SetScore evaluate_set(const fs::path& sequences, const fs::path& runs, const Reporter& report) {
  if (!fs::is_directory(sequences)) throw InputError::at(sequences, 0, "not a folder of sequences");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(sequences))
    if (fs::is_directory(e.path() / "mav0")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) throw InputError::at(sequences, 0, "holds no sequence (no */mav0)");
  // Every sequence is read and checked before any is scored: a broken one stops the set at once.
  for (const auto& d : dirs)
    if (!Sequence::open(d, report).volume())
      throw InputError::at(d / "gt" / "volume.yaml", 0, "missing: the volume S is needed to score");
  SetScore set;
  std::vector<AlarmScore> alarms;
  for (const auto& d : dirs) {
    const fs::path run = runs / d.filename();
    if (!fs::exists(run)) report.warning(run.string() + ": no run for sequence " + d.filename().string() + "; scored as empty");
    set.sequences.push_back(evaluate_run(d, run, report));
    set.pixels.merge(set.sequences.back().pixels);
    if (set.sequences.back().has_alarm_truth) alarms.push_back(set.sequences.back().alarms);
  }
  set.alarms = pool(alarms);
  return set;
}

json to_json(const Accumulator& a, const AlarmScore& alarms, bool has_alarm_truth) {
  json j;
  j["frames_scored"] = a.frames_scored;
  const PrCurve pr = pr_curve(a);
  j["aucpr"] = opt(pr.aucpr);
  j["recall_range"] = pr.recall_range ? json({(*pr.recall_range)[0], (*pr.recall_range)[1]}) : json(nullptr);
  json points = json::array();
  for (const auto& p : pr.points)
    points.push_back({{"tau1", std::isinf(p.tau1) ? json(nullptr) : json(p.tau1)},
                      {"precision", opt(p.precision)},
                      {"recall", opt(p.recall)}});
  j["pr"] = points;
  json comp = json::object();
  const auto& taus = completeness_taus();
  for (std::size_t k = 0; k < taus.size(); ++k) {
    std::string key = csv::Writer::number(taus[k]);
    comp[key] = a.edge_pixels ? json(static_cast<double>(a.covered[k]) / a.edge_pixels) : json(nullptr);
  }
  j["completeness"] = comp;
  j["covered"] = a.edge_pixels ? json(static_cast<double>(a.covered_any) / a.edge_pixels) : json(nullptr);
  const auto depth = [](const ErrorStats& s) {
    return json{{"count", s.count()}, {"median", opt(s.median())}, {"lt1", opt(s.share_below(1))}, {"lt3", opt(s.share_below(3))}};
  };
  j["depth"] = {{"obstacle", depth(a.obstacle)}, {"background", depth(a.background)}};
  j["labels"] = {{"recall", a.volume_pixels ? json(double(a.volume_recalled) / a.volume_pixels) : json(nullptr)},
                 {"precision", a.label_pixels ? json(double(a.label_correct) / a.label_pixels) : json(nullptr)}};
  if (has_alarm_truth)
    j["alarms"] = {{"hit_rate", opt(alarms.hit_rate())},
                   {"false_alarm_rate", opt(alarms.false_alarm_rate())},
                   {"first_alarm_m", opt(alarms.first_alarm_m)},
                   {"collisions", alarms.collisions}};
  else
    j["alarms"] = {{"hit_rate", nullptr}, {"false_alarm_rate", nullptr}, {"first_alarm_m", nullptr}, {"collisions", nullptr}};
  return j;
}

json to_json(const SequenceScore& s) { return to_json(s.pixels, s.alarms, s.has_alarm_truth); }

json to_json(const SetScore& s) {
  json seqs = json::object();
  bool any_alarm_truth = false;
  for (const auto& q : s.sequences) {
    seqs[q.name] = to_json(q);
    any_alarm_truth = any_alarm_truth || q.has_alarm_truth;
  }
  return {{"set", to_json(s.pixels, s.alarms, any_alarm_truth)}, {"sequences", seqs}};
}

}  // namespace thinobs::eval
