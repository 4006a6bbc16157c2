#pragma once
// `thinobs eval`: scores a run folder against a sequence's gt/ (EVAL.md), for
// one sequence or a whole set, as JSON (section 7), a table and a plot.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/report.hpp"
#include "tools/console.hpp"
#include "tools/eval/metrics.hpp"

namespace thinobs::eval {

struct SequenceScore {
  std::string name;
  Accumulator pixels;
  AlarmScore alarms;
  bool has_alarm_truth = false;  // gt/frames.csv was there
};

// Throws InputError when the sequence has no gt/volume.yaml or a file is malformed.
SequenceScore evaluate_run(const std::filesystem::path& sequence, const std::filesystem::path& run,
                           const Reporter& report = stderr_reporter());

struct SetScore {
  std::vector<SequenceScore> sequences;
  Accumulator pixels;  // pooled
  AlarmScore alarms;   // pooled
};
// Every sequence folder in `sequences` is scored against the run folder of the same name in `runs`.
SetScore evaluate_set(const std::filesystem::path& sequences, const std::filesystem::path& runs,
                      const Reporter& report = stderr_reporter());

// The object of EVAL.md section 7.
nlohmann::json to_json(const Accumulator& pixels, const AlarmScore& alarms, bool has_alarm_truth);
nlohmann::json to_json(const SequenceScore& s);
// {"set": {...}, "sequences": {"name": {...}, ...}}
nlohmann::json to_json(const SetScore& s);

// A table for people: one row per scored object (name, json).
std::string table(const std::vector<std::pair<std::string, nlohmann::json>>& rows);

// PR curve and completeness curve of one or more methods, side by side.
void plot(const std::filesystem::path& png, const std::vector<std::pair<std::string, nlohmann::json>>& curves,
          const std::string& title);

}  // namespace thinobs::eval
