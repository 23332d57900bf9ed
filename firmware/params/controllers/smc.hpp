// The sliding-mode controller's parameters (control/controllers/smc_controller.hpp), one row
// each: X(controller, index, field, "name", "unit", min, max, default, "meaning"), as
// params/controllers/pid.hpp describes.
//
// The defaults: the sliding surface's lambda at 1.5 rad/s for the translations and 3 rad/s
// for the rotations, and a switching gain and boundary layer whose ratio k / phi (3.3 and
// 10 1/s) makes the law inside the layer a PD of kp = lambda k / phi and kd = lambda + k / phi
// (5 and 4.8 for the translations). Outside the layer the push is k whatever the error, so that a
// step's large first error asks no more of the legs than they can give.
#pragma once

#define STEWART_SMC_PARAMS(X)                                                    \
  X(smc, 0, lambda_translation, "smc_lambda_translation", "1/s", 0.0, 50.0, 1.5, \
    "SMC: the sliding surface s = e_rate + lambda e, x, y, z")                   \
  X(smc, 1, gain_translation, "smc_gain_translation", "m/s^2", 0.0, 10.0, 0.01,  \
    "SMC: the switching acceleration, x, y, z")                                  \
  X(smc, 2, layer_translation, "smc_layer_translation", "m/s", 1e-6, 1.0, 0.003, \
    "SMC: the boundary layer (within it the switch is linear in s), x, y, z")    \
  X(smc, 3, lambda_rotation, "smc_lambda_rotation", "1/s", 0.0, 50.0, 3.0,       \
    "SMC: the sliding surface, roll, pitch, yaw")                                \
  X(smc, 4, gain_rotation, "smc_gain_rotation", "rad/s^2", 0.0, 100.0, 0.1,      \
    "SMC: the switching angular acceleration, roll, pitch, yaw")                 \
  X(smc, 5, layer_rotation, "smc_layer_rotation", "rad/s", 1e-6, 10.0, 0.01,     \
    "SMC: the boundary layer, roll, pitch, yaw")
