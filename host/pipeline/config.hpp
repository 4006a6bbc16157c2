#pragma once
// The detector's YAML configuration: every parameter of DetectorConfig, with
// its meaning and default, in one table (host/pipeline/config.cpp). A file may set any
// subset; an unknown key or a value outside its domain stops before any work, naming
// file:line and the key.
#include <filesystem>
#include <optional>
#include <string>

#include "host/pipeline/detector.hpp"
#include "host/report.hpp"

namespace thinobs {

// A parameter outside its domain (the table in host/pipeline/config.cpp: finite, its
// range, an integer where the field is one) or two out of their order (min_rho
// < max_rho, cnt_l <= cnt_h, ...): the keys ("section.key") and what was expected.
struct ConfigProblem {
  std::string key, other;  // other: the second key of an order, else empty
  std::string what;
};
// The first problem of a configuration, or nullopt when it is valid. The
// Detector refuses a configuration that has one.
std::optional<ConfigProblem> config_problem(const DetectorConfig& config);

// Reads `file` over `config`. Returns true when the file names a volume S.
bool load_config(const std::filesystem::path& file, DetectorConfig& config);

// The whole configuration as a commented YAML file (the defaults when given a
// default-constructed config): `thinobs config` prints it.
std::string config_yaml(const DetectorConfig& config);

}  // namespace thinobs
