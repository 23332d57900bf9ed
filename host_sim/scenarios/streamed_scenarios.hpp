// The simulator's scenarios that are streamed trajectories, as a user's own file is streamed,
// rather than the firmware's built-in ones: `random` and `multisine` (below), scaled alike.
//
// `random`: a smooth trajectory in all six axes drawn from a seed.
//
// Each axis is a sum of `components` sinusoids with random frequencies (f_min_hz..f_max_hz),
// phases and weights, about the home pose, faded in over fade_s (smoothstep: the trajectory
// starts at home, at rest, where a calibration leaves the platform). The whole excursion is
// then scaled by the largest factor, at most 1, that keeps every leg inside its stroke less
// stroke_margin_m and no faster than speed_fraction of the loaded actuator's speed (the
// firmware's too_fast bound, runtime::make_command_limits), found by bisection on the sampled trajectory. The result is
// the CSV text of scenarios/trajectory.hpp, rows sample_s apart, streamed like any file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/types.hpp"
#include "params/profile.hpp"

namespace stewart::scenarios {

struct RandomTrajectorySpec {
  double duration_s = 20.0;
  double sample_s = 0.05;  // rows of the CSV (the stream's own point spacing)
  int components = 3;      // sinusoids per axis
  double f_min_hz = 0.05;
  double f_max_hz = 0.4;  // the sine scenario is 0.16 Hz
  double fade_s = 2.0;
  // Largest excursion per axis before scaling, m and rad: about the sine scenario's 0.1 rad
  // of roll and pitch, and a few centimetres, which the stroke allows together near home.
  model::Vec6 amplitude_max = (model::Vec6() << 0.02, 0.02, 0.015, 0.08, 0.08, 0.1).finished();
  double speed_fraction = 0.4;    // of the loaded leg speed; the sine asks ~0.3 of it
  double stroke_margin_m = 0.01;  // kept from either end of each leg's stroke
};

struct RandomTrajectory {
  std::string csv;     // t,x,y,z,roll,pitch,yaw
  double scale = 0.0;  // the factor applied to the drawn excursion, 0..1
  double peak_leg_speed_m_s = 0.0;
  double min_stroke_margin_m = 0.0;  // the closest any leg comes to an end of its stroke
};

// Deterministic in (profile, seed, spec). spec must hold positive times, f_min <= f_max and
// 1 <= components <= 16; otherwise the result's csv is empty.
RandomTrajectory random_trajectory(const params::Profile& p, std::uint64_t seed, const RandomTrajectorySpec& spec);

// The `multisine` scenario, for the frequency response (tools/frf.py): `lines` sinusoids on
// the harmonics of 1 / period_s, log-spaced from f_min_hz to f_max_hz, zipped over the axes
// asked for (line i to the i-th of them, round and round: no two axes share a line, so one
// run measures every axis's response at its own lines), with Schroeder's phases and a
// spectrum flat to corner_hz and falling as 1 / f above it. The first period fades in (an
// analysis drops it); `periods` in all. Scaled as the random scenario is: the largest factor
// at most 1 that keeps every leg stroke_margin_m from its ends and below speed_fraction of
// the loaded leg speed, for the whole excitation at once.
struct MultisineSpec {
  double period_s = 20.0;  // the lines' spacing is 1 / period_s
  int periods = 5;         // the first fades in
  double f_min_hz = 0.05;
  double f_max_hz = 8.0;
  int lines = 150;         // before rounding to harmonics (each at most once)
  unsigned axes = 0x3F;    // bit a: axis a (x y z roll pitch yaw) is excited
  double corner_hz = 0.3;  // the spectrum falls as 1 / f above it
  double sample_s = 0.02;  // rows of the CSV
  model::Vec6 amplitude_max = (model::Vec6() << 0.01, 0.01, 0.008, 0.04, 0.04, 0.05).finished();
  double speed_fraction = 0.4;
  double stroke_margin_m = 0.01;
};

struct Multisine : RandomTrajectory {
  std::vector<double> lines_hz[6];  // each axis's lines
};

// Empty csv for a spec out of its ranges (periods 2..100, lines 1..240, f_min < f_max, an axis).
Multisine multisine_trajectory(const params::Profile& p, const MultisineSpec& spec);

}  // namespace stewart::scenarios
