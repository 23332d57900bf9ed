// Parameters of the simulated plant and devices that the firmware does not know: solver
// settings, the lead screw, sensor noise. Values from docs/hardware.md where it
// gives them (marked), otherwise assumed with the reason beside them.
#pragma once

namespace stewart::sim {

struct PlantParams {
  int substeps;    // physics steps per 1 ms tick
  bool quickstep;  // dWorldQuickStep (iterative) instead of dWorldStep (direct)
  int quickstep_iterations;
  double erp;                     // joint error reduction per step
  double cfm;                     // constraint force mixing of the joints (m/N-ish, ODE units)
  double axial_inertia_fraction;  // leg axial inertia = this x transverse (the paper: 0)
  double backlash_m;              // free play between the nut and the leg
  double stop_erp;                // end stops of the sliders
  double stop_cfm;
  double bridge_limit_a;  // H-bridge current the motor's line holds up to
  // Coulomb friction in each actuator beyond what the datasheet's force-speed line holds (a
  // dry or worn screw, a stiff rod seal): the motor loses this much of its force, so its
  // free speed drops by the line's slope times it. 0 is the datasheet's actuator.
  double extra_friction_n;
  // A step in which every leg is held by its self-locking screw (or jammed) and no body
  // moves faster than these is not given to ODE: nothing can move in it (the screws hold
  // the weight, the motors are inside the backlash), so the plant keeps its state and only
  // the motors' side of the backlash advances. The hold phases cost nothing then.
  double rest_speed_m_s;  // <= 0: every step is given to ODE
  double rest_rate_rad_s;
  // The reference model: two bodies per leg, a universal joint at the base and a slider
  // between the parts (12 constraint rows per leg), as the plant was before issue 18. The
  // simulator's is one body per leg on a prismatic-universal joint (7 rows per leg), the
  // same dynamics (ode_plant.hpp); tests and make bench-plant hold the two side by side.
  bool two_body_legs;
};

inline constexpr PlantParams kPlantParams{
    1,      // 1 ms, the tick: the stiff parts (joints, the motor's 46 us electrical time
            //   constant) are constraints, solved implicitly, so the step is not limited
            //   by them; 2 substeps change the 10 s step run's e_t by 3 % (bench below)
    false,  // dWorldStep: QuickStep (20 iterations) was no faster on the 13-body model and
            //   left the step run's e_t_final 25 times larger
    20,
    0.2,     // ODE's recommended range 0.1-0.8; 0.2 removes drift over ~5 steps, no ringing
    1e-9,    // near-rigid joints; nonzero keeps the closed chains' LCP well conditioned
    1e-3,    // ODE needs a positive inertia about every axis; no leg can spin (the universal
             //   and slider joints lock it), so the value does not show in the motion
    0.3e-3,  // P16-P backlash, docs/hardware.md
    0.8,     // end stops are hard
    1e-8,
    2.0,    // L298N continuous current per channel, docs/hardware.md: 200 N at k_f = 100 N/A,
            //   twice the stall force; only a leg back-driven against its drive gets there
    0.0,    // the datasheet's actuator; campaigns spread it (stewart_sim --friction)
    1e-7,   // 0.1 um/s, about 1e-4 of a pot code per second: a leg that creeps slower is
    1e-6,   //   held, and the joints' residual error correction decays below it in a few steps
    false,  // one body per leg
};

// The reference plant (two bodies per leg, every step solved) with p's other settings.
constexpr PlantParams reference_plant(PlantParams p) {
  p.two_body_legs = true;
  p.rest_speed_m_s = 0.0;
  p.rest_rate_rad_s = 0.0;
  return p;
}

struct SensorParams {
  double adc_noise_lsb;      // potentiometer ADC noise, rms (docs/hardware.md)
  double euler_noise_deg;    // IMU Euler angle noise sigma (docs/hardware.md)
  double euler_bias_deg;     // maximum constant bias per axis (docs/hardware.md)
  double rate_noise_deg_s;   // body-rate noise sigma (docs/hardware.md)
  double rate_bias_deg_s;    // maximum constant bias per axis (docs/hardware.md)
  double imu_rate_hz;        // frame pairs per second (docs/hardware.md: about 150)
  double imu_short_after_s;  // the 0x14 frame follows its 0x2C frame by this (docs/hardware.md)
  double imu_baud;           // serial rate (docs/hardware.md)
  double mag_field[3];       // an Earth field in {B}, arbitrary units (not used by the EKF)
  // A potentiometer's calibration as the firmware does not know it: per leg, an offset of
  // the retracted code up to this many codes either way, and a span this fraction longer or
  // shorter, each drawn once from the seed (--pot-error; 0: the pots match the nominal
  // calibration exactly). A pot stays inside the converter's rails (devices/sensors.cpp).
  double pot_offset_max_codes;
  double pot_span_error_max;
};

inline constexpr SensorParams kSensorParams{
    1.0, 0.05, 0.1, 0.1, 0.05, 150.0, 3.4e-3, 921600.0, {0.2, 0.0, 0.45}, 0.0, 0.0,
};

}  // namespace stewart::sim
