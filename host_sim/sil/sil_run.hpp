// Software in the loop: the firmware (through bsp/host's shell) against the ODE plant and
// the simulated devices, in lockstep at 1 kHz, deterministic for a seed. One call runs one
// scenario from boot and returns the metrics of docs/architecture.md 9.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "control/controller_table.hpp"
#include "estimation/estimator_table.hpp"
#include "control/reference.hpp"
#include "params/profile.hpp"
#include "plant/ode_plant.hpp"
#include "sil/fault_spec.hpp"

namespace stewart::sim {

// A hold is judged once the reference has been at rest this long: the step scenario's
// last 5 s of each 10 s step, after its transient has settled.
inline constexpr double kHoldSettle_s = 5.0;

struct SilConfig {
  control::Scenario scenario = control::Scenario::step;
  std::string trajectory_file;  // streamed instead of a scenario when set
  // Or the trajectory's CSV text itself (the random scenario, scenarios/streamed_scenarios.hpp),
  // named in the summary by trajectory_name.
  std::string trajectory_text;
  std::string trajectory_name;
  double duration_s = 0.0;  // 0: the scenario's own length (hold: 10 s)
  std::uint64_t seed = 1;
  control::ControllerId controller = control::ControllerId::fl_lqr;  // control/controller_table.hpp
  estimation::EstimatorId estimator = estimation::EstimatorId::ekf;  // estimation/estimator_table.hpp
  const params::Profile* profile = &params::kDefault;
  // Parameters the operator sets in IDLE before anything else (stewart_sim --set), by their
  // rows in the parameter table (params/param_table.hpp).
  struct ParamSet {
    std::uint16_t id;
    std::string name;
    double value;
  };
  std::vector<ParamSet> param_sets;
  Payload payload;
  PlantParams plant = kPlantParams;
  SensorParams sensors = kSensorParams;
  std::string ideal;  // the --ideal list applied to sensors and plant (summary)
  std::vector<FaultEvent> faults;
  std::string pil_image;  // set: the zynq-pil image in QEMU instead of SIL
  // The fabric fast loop's RTL (Verilated, host_sim/rtl) in place of the C++ fast step.
  bool rtl_fast_loop = false;
  std::string out_dir;    // run.csv and summary.json here when set
  bool progress = false;  // a progress bar on stderr (runs of 5 s or more)
  // Calibrate first (the calibrate command, saving), then run the scenario with what it
  // found: as a user does on a platform whose pots the firmware does not know (--pot-error).
  bool calibrate = false;
  // The plant starts here instead of at home: a platform powered up where it was left
  // (--start-pose), for example to calibrate from anywhere in the workspace.
  bool has_start_pose = false;
  model::Vec6 start_pose = model::Vec6::Zero();
};

// What the calibration found against what the simulated pots are.
struct CalibrationReport {
  bool run = false;
  std::string phase, reason;                             // runtime::CalPhase / CalReason
  std::string leg_result[6];                             // runtime::CalLegResult
  int retracted[6] = {}, extended[6] = {};               // found (codes)
  double true_retracted[6] = {}, true_extended[6] = {};  // the pots' own, without noise
  double max_error_codes = 0.0;                          // largest |found - true| over both ends of every leg
  double duration_s = 0.0;                               // from the command to the end of the routine
  // Where it left the platform: the true pose then against home (-1: it did not end).
  double home_error_m = -1.0;    // translation, norm
  double home_error_rad = -1.0;  // Euler angles, norm
};

struct SilResult {
  bool ok = false;      // booted, armed and ran to the end
  std::string error;    // why not
  double sim_s = 0.0;   // scenario time simulated (after boot)
  double boot_s = 0.0;  // time to IDLE
  double wall_s = 0.0;
  double rtf = 0.0;
  double e_t_final = 0.0, e_l_final = 0.0, e_t_rms = 0.0, e_l_rms = 0.0;
  double duty_rms = 0.0;  // the six duties' rms over the scenario (run_metrics.hpp, EffortMeter)
  // e_l_final's parts over the same window: the mean norm of the estimate's error in the
  // pose (m and rad together, as e_l mixes them), the translation rates and the Euler rates.
  // Each part is at most e_l_final, and e_l_final at most their sum: where the estimate
  // fails, they say which sensor's information it lacks (the error budget of a slice).
  struct EstimationParts {
    double pose = 0.0, linear_rate = 0.0, angular_rate = 0.0;
  };
  EstimationParts e_l_final_parts;
  double max_error[6] = {};  // max |q - q_des| per axis after the first second
  // Holding still (HoldMeter), over the ticks at which the reference has been at rest for
  // kHoldSettle_s or more: `hold` over the run's last such stretch (the step scenario's
  // last 5 s), `holds` over all of them. duration_s = 0 when the run has no such tick.
  struct HoldFigures {
    double duration_s = 0.0;
    double sign_changes_per_s[6] = {};  // reversals of each leg's duty (+ to - or back)
    double rate_rms_m_s = 0.0;          // true rate rms, worst of x, y, z
    double rate_rms_rad_s = 0.0;        // true Euler-rate rms, worst of roll, pitch, yaw
  };
  HoldFigures hold, holds;
  std::uint32_t deadline_overruns = 0;
  std::uint64_t fw_heap_allocs = 0;
  std::uint32_t faults = 0;        // the firmware's fault bits at the end
  std::uint32_t faults_seen = 0;   // every bit raised during the run
  std::uint32_t first_faults = 0;  // the bits of the first tick that had any
  std::string final_mode;
  bool non_finite = false;  // a NaN or infinity in the plant or the estimate
  // Largest per-axis error of the gyro bias the firmware learned at init against the
  // simulated IMU's (rad/s); -1 when the estimator never initialised.
  double rate_bias_error_rad_s = -1.0;
  // PIL: instructions of the longest fast tick and slow step, counted by the firmware (-1 in SIL).
  long long fast_tick_insns_max = -1;
  long long slow_step_insns_max = -1;
  CalibrationReport calibration;
  std::vector<FaultEvent> injected;
  std::vector<double> detected_after_s;  // per injected fault: detection delay (-1: none)
  std::vector<double> due_after_s;       // ... and when it became detectable (fault_spec.hpp)
};

SilResult run_sil(const SilConfig& c);

// The summary as one line of JSON (the fields stewart_sim prints).
std::string summary_json(const SilConfig& c, const SilResult& r);

}  // namespace stewart::sim
