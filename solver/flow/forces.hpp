// SPDX-License-Identifier: MIT
// Forces and moments by integrating the surface pressure over wing and sting (geometry.md),
// about the apex, from the apex to the trailing edge: the model as a wind-tunnel balance sees
// it, the wing with the sting fairing it carries; the sting behind the trailing edge belongs to
// the support (it runs on to the outflow boundary here, and the pressure on that long slender
// body would otherwise enter C_L and dominate C_m). Pressure on a body of revolution about x
// has no rolling moment, so C_l does not depend on where the sting is cut. Reported: coefficients
// of the force in body axes (C_X, C_Y, C_Z) and wind axes (C_D along the free stream, C_L
// perpendicular to it in the vertical plane, C_Y sideways), and of the moment about the body axes
// (C_l, C_m, C_n), all with q_inf S_ref (and l_ref). The port (y < 0) and starboard (y > 0) halves,
// each with its half of the sting, are also reported apart. The pressure is p - p_inf, so the open
// end where the sting is cut adds nothing, and the surface pressure is the same wall pressure the
// residual uses.
#pragma once

#include "bc/boundaries.hpp"
#include "case/case.hpp"
#include "core/field.hpp"
#include "core/state.hpp"
#include "grid/block.hpp"

namespace rollsim::flow {

struct ForceReferences {
  double s_ref = 0.46;  // reference area [c_r^2] (testcase.md: 0.46 m^2 on a 1 m root chord)
  double l_ref = 1.0;   // reference length of every moment [c_r]
};

// The case's references (testcase.md) in root chords: S_ref / l_ref^2, and l_ref.
inline ForceReferences force_references(const MotionSettings& motion) {
  return {motion.s_ref / (motion.l_ref * motion.l_ref), 1.0};
}

struct HalfWing {
  double CL = 0.0;  // lift of the half (wind axes)
  double Cl = 0.0;  // rolling moment of the half about +x
};

struct ForceCoefficients {
  Vec3 body_force = Vec3::Zero();  // (C_X, C_Y, C_Z), body axes
  Vec3 moment = Vec3::Zero();      // (C_l, C_m, C_n) about the apex, body axes
  double CL = 0.0;
  double CD = 0.0;
  double CY = 0.0;  // side force, wind axes
  HalfWing port;
  HalfWing starboard;

  double Cl() const { return moment[0]; }
  double Cm() const { return moment[1]; }
  double Cn() const { return moment[2]; }
};

// The wall pressure of every k = 0 face (NaN-free; 0 on faces that are not walls) is the
// one of bc::wall_pressure under bc's rule; alpha and phi set the wind axes. A grid in body axes
// has grid_roll_deg 0; a grid rolled by phi in the wind frame (a free-to-roll run) has
// grid_roll_deg = phi, and its vectors are turned back into body axes.
ForceCoefficients integrate_forces(const grid::Block& block,
                                   const bc::BlockBoundaries& bc,
                                   const Field<Prim>& W,
                                   const Gas& gas,
                                   double p_inf,
                                   double alpha_deg,
                                   double phi_deg,
                                   const ForceReferences& refs,
                                   double grid_roll_deg = 0.0);

// C_p = (p_w - p_inf) / q_inf of each k = 0 face (i, j); on wake-cut faces the mean of the two
// cells beside the cut.
Array3<double> surface_pressure_coefficient(const grid::Block& block,
                                            const bc::BlockBoundaries& bc,
                                            const Field<Prim>& W,
                                            const Gas& gas,
                                            double p_inf);

}  // namespace rollsim::flow
