// Every estimator the firmware can run, declared once, as the controllers are
// (control/controller_table.hpp): the link's estimator id, the names stewartctl, the HMI,
// the simulator and the campaigns take, telemetry's name, each estimator's parameters (their
// rows in the parameter table) and docs/estimators.md all come from this list.
//
// Light on purpose (no Eigen, no estimator code): the station's programs and the parameter
// table include it. The estimators themselves are in estimation/estimator_bank.hpp.
//
// To add an estimator: its class (estimation/estimator.hpp says what it must offer) in
// estimation/estimators/ and its header in estimator_bank.hpp; its parameters, if it has
// any, in params/estimators/ and that header below; one line in the list with the next
// free id.
#pragma once

#include <cstddef>
#include <cstdint>

#include "params/estimators/complementary.hpp"
#include "params/plugin_rows.hpp"

// X(id, member, Class, "name", "what it is, in a line", PARAMS)
// PARAMS is the estimator's list of parameters (params/estimators/), or STEWART_NO_PARAMS.
// Its noise figures (ekf_* in the parameter table) are the EKF's, declared with the fixed rows.
#define STEWART_ESTIMATORS(X)                                                                                         \
  X(0, ekf, EkfEstimator, "ekf",                                                                                      \
    "the paper's EKF: 12 states, legs, IMU angles and rates fused with their covariances, gated, IMU offsets learnt", \
    STEWART_NO_PARAMS)                                                                                                \
  X(1, complementary, ComplementaryEstimator, "complementary",                                                        \
    "forward kinematics of the legs in an alpha-beta filter, the gyro's rates blended in: no dynamic model, no "      \
    "Kalman gain",                                                                                                    \
    STEWART_COMPLEMENTARY_PARAMS)

namespace stewart::estimation {

enum class EstimatorId : std::uint8_t {
#define STEWART_ESTIMATOR_ENUM(id, member, Class, name, about, param_list) member = id,
  STEWART_ESTIMATORS(STEWART_ESTIMATOR_ENUM)
#undef STEWART_ESTIMATOR_ENUM
};

struct EstimatorInfo {
  EstimatorId id;
  const char* name;
  const char* about;
};

inline constexpr EstimatorInfo kEstimatorTable[] = {
#define STEWART_ESTIMATOR_INFO(id, member, Class, name, about, param_list) {EstimatorId::member, name, about},
    STEWART_ESTIMATORS(STEWART_ESTIMATOR_INFO)
#undef STEWART_ESTIMATOR_INFO
};
inline constexpr std::size_t kEstimatorCount = sizeof kEstimatorTable / sizeof kEstimatorTable[0];
static_assert(params::ids_are_rows(kEstimatorTable), "estimator ids must be 0, 1, 2, ... in the order of the list");

// Whether a link's byte names an estimator.
constexpr bool is_estimator(std::uint8_t id) { return id < kEstimatorCount; }
constexpr const EstimatorInfo* estimator_info(std::uint8_t id) {
  return is_estimator(id) ? &kEstimatorTable[id] : nullptr;
}
inline const char* estimator_name(EstimatorId id) { return kEstimatorTable[static_cast<std::size_t>(id)].name; }
// The estimator of this name; false if there is none.
inline bool parse_estimator(const char* name, EstimatorId& out) {
  const EstimatorInfo* e = params::row_named(kEstimatorTable, name);
  if (e != nullptr) out = e->id;
  return e != nullptr;
}

// Every estimator's parameters, under its member name (params.complementary.pose_gain).
struct EstimatorParams {
#define STEWART_ESTIMATOR_PARAM_GROUP(id, member, Class, name, about, param_list) \
  struct {                                                                        \
    param_list(STEWART_PLUGIN_PARAM_FIELD)                                        \
  } member;
  STEWART_ESTIMATORS(STEWART_ESTIMATOR_PARAM_GROUP)
#undef STEWART_ESTIMATOR_PARAM_GROUP
};

constexpr std::uint16_t estimator_param_id(EstimatorId e, int index) {
  return params::plugin_param_id(params::kEstimatorParamBase, static_cast<int>(e), index);
}
static_assert(params::kEstimatorParamBase + params::kPluginParamStride * kEstimatorCount <= 0xFFFFU,
              "the estimators' parameter ids fit the link's");
#define STEWART_ESTIMATOR_PARAM_CHECKS(id, member, Class, name, about, param_list) \
  param_list(STEWART_PLUGIN_PARAM_CHECK)
STEWART_ESTIMATORS(STEWART_ESTIMATOR_PARAM_CHECKS)
#undef STEWART_ESTIMATOR_PARAM_CHECKS

}  // namespace stewart::estimation
