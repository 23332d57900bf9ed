#include "trajectory/trajectory.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace stewart::scenarios {
namespace {

constexpr const char* kHeader = "t,x,y,z,roll,pitch,yaw";
constexpr std::size_t kMinRows = 4;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool parse_number(const std::string& field, double& out) {
  const std::string f = trim(field);
  if (f.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(f.c_str(), &end);
  return errno == 0 && end == f.c_str() + f.size() && std::isfinite(out);
}

// Solves A x = b for a symmetric positive definite pentadiagonal A given by its diagonal d,
// first off-diagonal e and second off-diagonal f (LDL^T without pivoting).
std::vector<double> solve_pentadiagonal(std::vector<double> d, std::vector<double> e, std::vector<double> f,
                                        std::vector<double> b) {
  const std::size_t n = d.size();
  // L has unit diagonal and two sub-diagonals l1, l2; D on the diagonal.
  std::vector<double> D(n), l1(n, 0.0), l2(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double di = d[i];
    if (i >= 1) di -= l1[i - 1] * l1[i - 1] * D[i - 1];
    if (i >= 2) di -= l2[i - 2] * l2[i - 2] * D[i - 2];
    D[i] = di;
    if (i + 1 < n) {
      double v = e[i];
      if (i >= 1) v -= l2[i - 1] * l1[i - 1] * D[i - 1];
      l1[i] = v / di;
    }
    if (i + 2 < n) l2[i] = f[i] / di;
  }
  for (std::size_t i = 0; i < n; ++i) {  // forward: L z = b
    if (i >= 1) b[i] -= l1[i - 1] * b[i - 1];
    if (i >= 2) b[i] -= l2[i - 2] * b[i - 2];
  }
  for (std::size_t i = 0; i < n; ++i) b[i] /= D[i];
  for (std::size_t k = n; k-- > 0;) {  // backward: L^T x = z
    if (k + 1 < n) b[k] -= l1[k] * b[k + 1];
    if (k + 2 < n) b[k] -= l2[k] * b[k + 2];
  }
  return b;
}

}  // namespace

bool Trajectory::load(const std::string& path, double smoothing, TrajectoryError& err) {
  std::ifstream in(path);
  if (!in) {
    t_.clear();
    err = TrajectoryError{0, "cannot open '" + path + "'"};
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), smoothing, err);
}

bool Trajectory::parse(const std::string& csv, double smoothing, TrajectoryError& err) {
  t_.clear();
  err = TrajectoryError{};
  if (!(smoothing >= 0.0) || !std::isfinite(smoothing)) {
    err = TrajectoryError{0, "smoothing must be a finite number >= 0"};
    return false;
  }
  std::istringstream in(csv);
  std::string line;
  int line_no = 0;
  bool header = false;
  std::vector<double> times;
  std::vector<model::Vec6> poses;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string l = trim(line);
    if (l.empty() || l[0] == '#') continue;
    if (!header) {
      std::string compact;
      for (char c : l) {
        if (c != ' ' && c != '\t') compact += c;
      }
      if (compact != kHeader) {
        err = TrajectoryError{line_no, std::string("expected the header '") + kHeader + "'"};
        return false;
      }
      header = true;
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream ls(l);
    std::string field;
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (!l.empty() && l.back() == ',') fields.push_back("");
    if (fields.size() != 7) {
      err = TrajectoryError{line_no, "expected 7 fields, found " + std::to_string(fields.size())};
      return false;
    }
    double v[7];
    for (int k = 0; k < 7; ++k) {
      if (!parse_number(fields[static_cast<std::size_t>(k)], v[k])) {
        err = TrajectoryError{line_no, "field " + std::to_string(k + 1) + " ('" +
                                           trim(fields[static_cast<std::size_t>(k)]) + "') is not a finite number"};
        return false;
      }
    }
    if (!times.empty() && !(v[0] > times.back())) {
      err = TrajectoryError{line_no, "time must increase strictly"};
      return false;
    }
    times.push_back(v[0]);
    model::Vec6 q;
    q << v[1], v[2], v[3], v[4], v[5], v[6];
    poses.push_back(q);
  }
  if (!header) {
    err = TrajectoryError{0, std::string("empty file: no header '") + kHeader + "'"};
    return false;
  }
  if (times.size() < kMinRows) {
    err = TrajectoryError{line_no,
                          "need at least " + std::to_string(kMinRows) + " rows, found " + std::to_string(times.size())};
    return false;
  }
  t_ = times;
  fit(poses, smoothing);
  return true;
}

void Trajectory::fit(const std::vector<model::Vec6>& poses, double smoothing) {
  const std::size_t n = t_.size();
  const std::size_t m = n - 2;  // interior knots
  std::vector<double> h(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = t_[i + 1] - t_[i];
  // Q (n x m): column j has 1/h_j, -1/h_j - 1/h_{j+1}, 1/h_{j+1} at rows j, j+1, j+2.
  // R (m x m): tridiagonal, (h_j + h_{j+1}) / 3 on the diagonal, h_{j+1} / 6 beside it.
  // A = R + lambda Q^T Q is pentadiagonal.
  std::vector<double> qa(m), qb(m), qc(m);
  for (std::size_t j = 0; j < m; ++j) {
    qa[j] = 1.0 / h[j];
    qc[j] = 1.0 / h[j + 1];
    qb[j] = -qa[j] - qc[j];
  }
  std::vector<double> d(m), e(m, 0.0), f(m, 0.0);
  for (std::size_t j = 0; j < m; ++j) {
    d[j] = (h[j] + h[j + 1]) / 3.0 + smoothing * (qa[j] * qa[j] + qb[j] * qb[j] + qc[j] * qc[j]);
    if (j + 1 < m) e[j] = h[j + 1] / 6.0 + smoothing * (qb[j] * qa[j + 1] + qc[j] * qb[j + 1]);
    if (j + 2 < m) f[j] = smoothing * (qc[j] * qa[j + 2]);
  }
  for (int c = 0; c < 6; ++c) {
    std::vector<double> y(n);
    for (std::size_t i = 0; i < n; ++i) y[i] = poses[i](c);
    std::vector<double> rhs(m);
    for (std::size_t j = 0; j < m; ++j) rhs[j] = qa[j] * y[j] + qb[j] * y[j + 1] + qc[j] * y[j + 2];
    const std::vector<double> gamma = solve_pentadiagonal(d, e, f, rhs);
    Channel& ch = ch_[c];
    ch.second.assign(n, 0.0);
    for (std::size_t j = 0; j < m; ++j) ch.second[j + 1] = gamma[j];
    ch.value = y;  // g = y - lambda Q gamma
    for (std::size_t j = 0; j < m; ++j) {
      ch.value[j] -= smoothing * qa[j] * gamma[j];
      ch.value[j + 1] -= smoothing * qb[j] * gamma[j];
      ch.value[j + 2] -= smoothing * qc[j] * gamma[j];
    }
  }
}

control::Reference Trajectory::sample(double t_s) const {
  control::Reference r{t_s, model::Vec6::Zero(), model::Vec6::Zero(), model::Vec6::Zero()};
  if (t_.empty()) return r;
  const bool before = t_s<t_.front(), after = t_s> t_.back();
  const double t = before ? t_.front() : (after ? t_.back() : t_s);
  // The knot interval containing t (binary search).
  std::size_t lo = 0, hi = t_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (t_[mid] <= t ? lo : hi) = mid;
  }
  const double h = t_[hi] - t_[lo];
  const double a = (t_[hi] - t) / h, b = (t - t_[lo]) / h;
  for (int c = 0; c < 6; ++c) {
    const Channel& ch = ch_[c];
    const double g0 = ch.value[lo], g1 = ch.value[hi], s0 = ch.second[lo], s1 = ch.second[hi];
    r.q(c) = a * g0 + b * g1 + ((a * a * a - a) * s0 + (b * b * b - b) * s1) * h * h / 6.0;
    if (!before && !after) {
      r.qdot(c) = (g1 - g0) / h - (3 * a * a - 1) * h * s0 / 6.0 + (3 * b * b - 1) * h * s1 / 6.0;
      r.qddot(c) = a * s0 + b * s1;
    }
  }
  return r;
}

}  // namespace stewart::scenarios
