#pragma once
// The detector's YAML configuration: every parameter of DetectorConfig, with
// its meaning and default, in one table (host/config.cpp). A file may set any
// subset; an unknown key or a bad value stops before any work, naming file:line.
#include <filesystem>
#include <string>

#include "host/detector.hpp"
#include "host/error.hpp"

namespace thinobs {

// Reads `file` over `config`. Returns true when the file names a volume S.
bool load_config(const std::filesystem::path& file, DetectorConfig& config);

// The whole configuration as a commented YAML file (the defaults when given a
// default-constructed config): `thinobs config` prints it.
std::string config_yaml(const DetectorConfig& config);

}  // namespace thinobs
