// A small JSON writer for the command-line programs: numbers round-trip (%.17g), and
// non-finite numbers, which JSON cannot carry, are written as null.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Core>

namespace stewart::apps {

class Json {
 public:
  Json& begin_object() { return open('{'); }
  Json& end_object() { return close('}'); }
  Json& begin_array() { return open('['); }
  Json& end_array() { return close(']'); }
  Json& key(const char* k) {
    separator();
    out_ += '"';
    out_ += k;
    out_ += "\":";
    after_key_ = true;
    return *this;
  }
  Json& number(double v) {
    separator();
    if (!std::isfinite(v)) {
      out_ += "null";
    } else {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      out_ += buf;
    }
    return *this;
  }
  Json& integer(long long v) {
    separator();
    out_ += std::to_string(v);
    return *this;
  }
  Json& boolean(bool v) {
    separator();
    out_ += v ? "true" : "false";
    return *this;
  }
  Json& string(const char* s) {
    separator();
    out_ += '"';
    for (const char* c = s; *c != '\0'; ++c) {
      if (*c == '"' || *c == '\\') out_ += '\\';
      out_ += *c;
    }
    out_ += '"';
    return *this;
  }
  template <class Derived>
  Json& vector(const Eigen::MatrixBase<Derived>& v) {
    begin_array();
    for (Eigen::Index i = 0; i < v.size(); ++i) number(v(i));
    return end_array();
  }
  template <class Derived>
  Json& matrix(const Eigen::MatrixBase<Derived>& m) {  // an array of rows
    begin_array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) vector(m.row(r));
    return end_array();
  }
  const std::string& str() const { return out_; }

 private:
  Json& open(char c) {
    separator();
    out_ += c;
    first_ = true;
    return *this;
  }
  Json& close(char c) {
    out_ += c;
    first_ = false;
    return *this;
  }
  void separator() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_ && !out_.empty()) out_ += ',';
    first_ = false;
  }
  std::string out_;
  bool first_ = true;
  bool after_key_ = false;
};

}  // namespace stewart::apps
