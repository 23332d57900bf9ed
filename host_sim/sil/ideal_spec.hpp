// Imperfections of the simulated hardware that a SIL run can switch off, from an --ideal
// list, to measure what each one costs (an error budget). A run with any of them off is no
// longer the hardware of docs/hardware.md; its summary names them.
//   LIST := NAME (',' NAME)*
//   adc_noise   potentiometer ADC noise (quantisation stays)
//   gyro_noise  IMU body-rate noise
//   gyro_bias   IMU body-rate bias
//   euler_noise IMU Euler-angle noise
//   euler_bias  IMU Euler-angle bias
//   backlash    lead-screw backlash
#pragma once

#include <string>

#include "plant/plant_params.hpp"

namespace stewart::sim {

// Zeroes the named imperfections in sensors and plant. On error (an unknown or repeated
// name, an empty list or item) returns false with a message, and changes nothing.
bool apply_ideal_spec(const std::string& list, SensorParams& sensors, PlantParams& plant, std::string& error);

}  // namespace stewart::sim
