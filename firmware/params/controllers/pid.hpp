// The PID controller's parameters (control/controllers/pid_controller.hpp), one row each:
//   X(controller, index, field, "name", "unit", min, max, default, "meaning")
// The controller table (control/controller_table.hpp) names this list in the PID's row, and
// from it come the fields the controller reads, the rows of the parameter table (link ids
// from the controller's id and the index: rows may be added, never renumbered) and their
// lines in docs/parameters.md.
//
// The defaults: kd = 3 w and kp = 3 w^2, as the triple pole at -w of (s + w)^3 would have
// them, with w = 1 rad/s for the translations and 2 rad/s for the rotations, and ki a tenth
// of that pole's w^3. Measured on the SIL (seeds 1-5, step and sine, medians, with and
// without a 3 kg payload the model does not know): w = 1.5 and 3 rad/s track the nominal
// step 40 % worse and, with the payload, fault on the sine in 5 of 5 runs (the legs reach
// full duty behind a command that leads them: a leg's tracking fault); w = 4 fails the
// nominal sine too. A full ki = w^3 costs the sine a quarter of its rms error, because the
// fast loop's own integral already removes the legs' steady errors; a tenth keeps a slow
// integral for what the model does not know. docs/controllers.md has the figures.
#pragma once

#define STEWART_PID_PARAMS(X)                                                           \
  X(pid, 0, kp_translation, "pid_kp_translation", "1/s^2", 0.0, 400.0, 3.0,             \
    "PID: acceleration per metre of x, y, z error")                                     \
  X(pid, 1, ki_translation, "pid_ki_translation", "1/s^3", 0.0, 4000.0, 0.1,            \
    "PID: acceleration per metre-second of integrated x, y, z error")                   \
  X(pid, 2, kd_translation, "pid_kd_translation", "1/s", 0.0, 100.0, 3.0,               \
    "PID: acceleration per metre per second of x, y, z rate error")                     \
  X(pid, 3, kp_rotation, "pid_kp_rotation", "1/s^2", 0.0, 400.0, 12.0,                  \
    "PID: angular acceleration per radian of roll, pitch, yaw error")                   \
  X(pid, 4, ki_rotation, "pid_ki_rotation", "1/s^3", 0.0, 4000.0, 0.8,                  \
    "PID: angular acceleration per radian-second of integrated roll, pitch, yaw error") \
  X(pid, 5, kd_rotation, "pid_kd_rotation", "1/s", 0.0, 100.0, 6.0,                     \
    "PID: angular acceleration per radian per second of roll, pitch, yaw rate error")   \
  X(pid, 6, integral_limit_m_s, "pid_integral_limit_m_s", "m s", 0.0, 1.0, 0.002,       \
    "PID: anti-windup, the largest integrated x, y, z error, either sign")              \
  X(pid, 7, integral_limit_rad_s, "pid_integral_limit_rad_s", "rad s", 0.0, 1.0, 0.01,  \
    "PID: anti-windup, the largest integrated roll, pitch, yaw error, either sign")
