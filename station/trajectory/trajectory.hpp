// Trajectory files for the `stream` scenario: CSV with the header `t,x,y,z,roll,pitch,yaw`
// (seconds, metres, radians), one pose per row, time strictly increasing, at least 4 rows.
// Rates and accelerations come from a smoothing cubic spline per channel (Reinsch: the
// spline g minimising sum (y_i - g(t_i))^2 + lambda * integral g''^2, natural ends);
// lambda = 0 interpolates. The host holds the file; the firmware receives points.
#pragma once

#include <string>
#include <vector>

#include "control/reference.hpp"
#include "model/types.hpp"

namespace stewart::scenarios {

struct TrajectoryError {
  int line = 0;         // 1-based line of the file; 0 when the file itself is the problem
  std::string message;  // empty when there is no error
  bool ok() const { return message.empty(); }
};

class Trajectory {
 public:
  // Parses CSV text. On error returns false, fills `err`, and leaves the trajectory empty.
  bool parse(const std::string& csv, double smoothing, TrajectoryError& err);
  bool load(const std::string& path, double smoothing, TrajectoryError& err);

  double start_s() const { return t_.empty() ? 0.0 : t_.front(); }
  double end_s() const { return t_.empty() ? 0.0 : t_.back(); }
  std::size_t rows() const { return t_.size(); }
  // The smoothed reference at t, clamped to [start, end] (at rest outside).
  control::Reference sample(double t_s) const;

 private:
  struct Channel {
    std::vector<double> value;   // smoothed values at the knots
    std::vector<double> second;  // second derivatives at the knots (0 at the ends)
  };
  void fit(const std::vector<model::Vec6>& poses, double smoothing);
  std::vector<double> t_;
  Channel ch_[6];
};

}  // namespace stewart::scenarios
