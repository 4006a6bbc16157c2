// The table `thinobs eval` prints for people.
#include <cstdio>
#include <sstream>

#include "tools/eval/evaluate.hpp"

namespace thinobs::eval {

namespace {

std::string cell(const nlohmann::json& v, const char* fmt = "%.3f") {
  if (v.is_null()) return "-";
  char buf[32];
  if (v.is_number_integer()) std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(v.get<long long>()));
  else std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return buf;
}

}  // namespace

std::string table(const std::vector<std::pair<std::string, nlohmann::json>>& rows) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "%-24s %6s %6s | %6s %6s %6s %6s %6s %6s %6s | %8s %6s %6s | %8s %6s %6s | %6s %6s | %6s %6s %6s %4s\n",
                "sequence", "frames", "AUCPR", "c0.5", "c1", "c2", "c3", "c5", "c10", "cov", "obs.n", "med", "<1px", "bg.n",
                "med", "<1px", "lab.R", "lab.P", "hit", "FA", "first", "col");
  out << line;
  for (const auto& [name, j] : rows) {
    const auto& c = j["completeness"];
    const auto& o = j["depth"]["obstacle"];
    const auto& b = j["depth"]["background"];
    const auto& a = j["alarms"];
    std::snprintf(line, sizeof line,
                  "%-24s %6s %6s | %6s %6s %6s %6s %6s %6s %6s | %8s %6s %6s | %8s %6s %6s | %6s %6s | %6s %6s %6s %4s\n",
                  name.substr(0, 24).c_str(), cell(j["frames_scored"]).c_str(), cell(j["aucpr"]).c_str(),
                  cell(c["0.5"]).c_str(), cell(c["1"]).c_str(), cell(c["2"]).c_str(), cell(c["3"]).c_str(),
                  cell(c["5"]).c_str(), cell(c["10"]).c_str(), cell(j["covered"]).c_str(), cell(o["count"]).c_str(), cell(o["median"], "%.2f").c_str(),
                  cell(o["lt1"]).c_str(), cell(b["count"]).c_str(), cell(b["median"], "%.2f").c_str(),
                  cell(b["lt1"]).c_str(), cell(j["labels"]["recall"]).c_str(), cell(j["labels"]["precision"]).c_str(),
                  cell(a["hit_rate"]).c_str(), cell(a["false_alarm_rate"]).c_str(),
                  cell(a["first_alarm_m"], "%.2f").c_str(), cell(a["collisions"]).c_str());
    out << line;
  }
  out << "c<tau>: completeness at tau px; cov: covered (an edge predicted within 2 px at any depth); obs/bg: depth error of obstacle / background pixels (count, median px, "
         "share < 1 px);\nlab.R/P: label recall / precision; hit, FA: alarm hit and false-alarm rates; first: first-alarm "
         "distance [m]; col: collisions.\n";
  return out.str();
}

}  // namespace thinobs::eval
