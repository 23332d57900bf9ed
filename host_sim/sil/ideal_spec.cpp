#include "sil/ideal_spec.hpp"

#include <cstddef>

namespace stewart::sim {
namespace {

struct Item {
  const char* name;
  void (*zero)(SensorParams&, PlantParams&);
};

constexpr Item kItems[] = {
    {"adc_noise", [](SensorParams& s, PlantParams&) { s.adc_noise_lsb = 0.0; }},
    {"gyro_noise", [](SensorParams& s, PlantParams&) { s.rate_noise_deg_s = 0.0; }},
    {"gyro_bias", [](SensorParams& s, PlantParams&) { s.rate_bias_deg_s = 0.0; }},
    {"euler_noise", [](SensorParams& s, PlantParams&) { s.euler_noise_deg = 0.0; }},
    {"euler_bias", [](SensorParams& s, PlantParams&) { s.euler_bias_deg = 0.0; }},
    {"backlash", [](SensorParams&, PlantParams& p) { p.backlash_m = 0.0; }},
};
constexpr std::size_t kCount = sizeof kItems / sizeof kItems[0];

std::string names() {
  std::string s;
  for (const Item& it : kItems) s += std::string(s.empty() ? "" : ", ") + it.name;
  return s;
}

}  // namespace

bool apply_ideal_spec(const std::string& list, SensorParams& sensors, PlantParams& plant, std::string& error) {
  SensorParams s = sensors;
  PlantParams p = plant;
  bool seen[kCount] = {};
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    std::size_t k = 0;
    while (k < kCount && name != kItems[k].name) ++k;
    if (k == kCount) {
      error = "--ideal: unknown imperfection '" + name + "' (" + names() + ")";
      return false;
    }
    if (seen[k]) {
      error = "--ideal: '" + name + "' given twice";
      return false;
    }
    seen[k] = true;
    kItems[k].zero(s, p);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  sensors = s;
  plant = p;
  return true;
}

}  // namespace stewart::sim
