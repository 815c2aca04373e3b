#pragma once
/// \file
/// Stationary-agent (sensor) messages: a mobile agent at a sensor's location queries it on arrival;
/// the sensor answers with its detection log since the previous query (§3.3.1: short-range link).

#include <cstdint>
#include <vector>

namespace vigil::sim {

struct SensorQuery {
  std::uint32_t agent = 0;
  std::uint32_t stationary = 0;
  double time = 0.0;  ///< arrival time of the agent

  bool operator==(const SensorQuery&) const = default;
};

struct SensorReport {
  std::uint32_t stationary = 0;
  std::uint32_t agent = 0;  ///< who asked
  double query_time = 0.0;
  std::uint32_t visits = 0;  ///< queries answered so far (this one included)
  std::vector<double>
      detections;  ///< times of detections since the previous query (mission-defined)

  bool operator==(const SensorReport&) const = default;
};

}  // namespace vigil::sim
