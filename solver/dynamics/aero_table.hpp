// SPDX-License-Identifier: MIT
// The level-2 model's coefficient table (testcase.md 8): the roll moment of steady level-3
// solutions at a set of roll angles, for the sweep upwards in phi and the sweep downwards, each
// reduced to C_l at neutral elevons and its elevon derivative. At a fixed angle of attack of the
// roll axis, alpha_eff = atan(tan alpha cos phi) and beta_eff = asin(sin alpha sin phi) are
// functions of phi alone, so the table is indexed by phi. Plain data: dynamics/level2.hpp reads
// it, flow/aero_database.hpp builds it, case/case_json.cpp writes it as the case key model.table.
#pragma once

#include <vector>

namespace rollsim::dynamics {

// One sweep's coefficients at the table's roll angles.
struct TableBranch {
  std::vector<double> cl;        // C_l at delta = 0
  std::vector<double> cl_delta;  // dC_l / d delta [per rad of elevon deflection]

  bool operator==(const TableBranch&) const = default;
};

struct AeroTable {
  double alpha_deg = 17.0;      // angle of attack of the roll axis it was computed at [deg]
  double mach = 0.5;            // free-stream Mach number it was computed at
  std::vector<double> phi_deg;  // roll angles, strictly increasing [deg]
  TableBranch up;               // swept from the lowest phi upwards
  TableBranch down;             // swept from the highest phi downwards
  double clp = 0.0;             // roll damping dC_l / d(dphi/dtau) [per rad per unit tau]

  bool operator==(const AeroTable&) const = default;
};

}  // namespace rollsim::dynamics
