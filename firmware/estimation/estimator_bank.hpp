// One instance of every estimator of the table (estimator_table.hpp), and the switch that
// calls the selected one. Only the selected one runs: the others keep whatever state they
// had and start again from init when they are selected. The firmware's slow step includes
// it; nothing on the station does.
//
// A new estimator's header goes in the list of includes below.
#pragma once

#include <utility>

#include "estimation/estimator.hpp"
#include "estimation/estimator_table.hpp"
#include "estimation/estimators/complementary_estimator.hpp"
#include "estimation/estimators/ekf_estimator.hpp"

namespace stewart::estimation {

class EstimatorBank {
  // Declared before their callers: their return types are deduced.
  // f on the selected estimator (a switch, not pointers: the compiler sees every call).
  template <class F>
  decltype(auto) visit(F&& f) {
    return visit_in(*this, std::forward<F>(f));
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return visit_in(*this, std::forward<F>(f));
  }
  template <class Self, class F>
  static decltype(auto) visit_in(Self& self, F&& f) {
    switch (self.selected_) {
#define STEWART_ESTIMATOR_VISIT(id, member, Class, name, about, param_list) \
  case EstimatorId::member: return std::forward<F>(f)(self.member##_);
      STEWART_ESTIMATORS(STEWART_ESTIMATOR_VISIT)
#undef STEWART_ESTIMATOR_VISIT
    }
    return std::forward<F>(f)(self.ekf_);  // not reached: selected_ is always a row
  }

 public:
  explicit EstimatorBank(const EstimatorSetup& s) noexcept
      : selected_(EstimatorId::ekf)
#define STEWART_ESTIMATOR_INIT(id, member, Class, name, about, param_list) , member##_(s)
            STEWART_ESTIMATORS(STEWART_ESTIMATOR_INIT)
#undef STEWART_ESTIMATOR_INIT
  {
  }

  // Another estimator, from its init: the caller puts the supervisor in INIT.
  void select(EstimatorId which, const EstimatorSetup& s) noexcept {
    selected_ = which;
    restart(s);
  }
  // The selected one afresh (a cleared fault, the end of a calibration): not initialised.
  void restart(const EstimatorSetup& s) noexcept {
    switch (selected_) {
#define STEWART_ESTIMATOR_RESTART(id, member, Class, name, about, param_list) \
  case EstimatorId::member: member##_ = Class(s); break;
      STEWART_ESTIMATORS(STEWART_ESTIMATOR_RESTART)
#undef STEWART_ESTIMATOR_RESTART
    }
  }
  // New parameters for every estimator; their states stay.
  void configure(const EstimatorSetup& s) noexcept {
#define STEWART_ESTIMATOR_CONFIGURE(id, member, Class, name, about, param_list) member##_.configure(s);
    STEWART_ESTIMATORS(STEWART_ESTIMATOR_CONFIGURE)
#undef STEWART_ESTIMATOR_CONFIGURE
  }

  EstimatorInit init(const model::Vec6& legs_m, const model::Vec3& euler_rad) noexcept {
    return visit([&](auto& e) { return e.init(legs_m, euler_rad); });
  }
  void predict(const model::Vec6& accel_cmd) noexcept {
    visit([&](auto& e) { e.predict(accel_cmd); });
  }
  void update(const Measurements& z) noexcept {
    visit([&](auto& e) { e.update(z); });
  }
  const model::Vec12& state() const noexcept {
    return visit([](const auto& e) -> const model::Vec12& { return e.state(); });
  }
  const model::Mat12& covariance() const noexcept {
    return visit([](const auto& e) -> const model::Mat12& { return e.covariance(); });
  }
  bool initialised() const noexcept {
    return visit([](const auto& e) { return e.initialised(); });
  }
  bool fault() const noexcept {
    return visit([](const auto& e) { return e.fault(); });
  }
  bool learning_imu_offsets() const noexcept {
    return visit([](const auto& e) { return e.learning_imu_offsets(); });
  }
  double rate_noise_ratio() const noexcept {
    return visit([](const auto& e) { return e.rate_noise_ratio(); });
  }
  const model::Vec3& rate_bias_rad_s() const noexcept {
    return visit([](const auto& e) -> const model::Vec3& { return e.rate_bias_rad_s(); });
  }
  EstimatorHealth health() const noexcept {
    return visit([](const auto& e) { return e.health(); });
  }

  EstimatorId selected() const noexcept { return selected_; }
#define STEWART_ESTIMATOR_GET(id, member, Class, name, about, param_list) \
  const Class& member() const noexcept { return member##_; }
  STEWART_ESTIMATORS(STEWART_ESTIMATOR_GET)
#undef STEWART_ESTIMATOR_GET

 private:
  EstimatorId selected_;
#define STEWART_ESTIMATOR_MEMBER(id, member, Class, name, about, param_list) Class member##_;
  STEWART_ESTIMATORS(STEWART_ESTIMATOR_MEMBER)
#undef STEWART_ESTIMATOR_MEMBER
};

}  // namespace stewart::estimation
