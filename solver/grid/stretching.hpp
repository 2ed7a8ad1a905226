// SPDX-License-Identifier: MIT
// One-dimensional point distributions on [0, 1] with prescribed end spacings (Vinokur's
// tanh/tan stretching functions, NASA CR-3313 / J. Comput. Phys. 50, 1983).
#pragma once

#include <vector>

namespace rollsim::grid {

// cells + 1 increasing values from 0 to 1 whose first interval is about `first` and whose last
// interval is about `last` (both as fractions of the whole length).
std::vector<double> two_sided_stretching(int cells, double first, double last);

// cells + 1 increasing values from 0 to 1 whose first interval is about `first`; the
// distribution grows smoothly towards 1.
std::vector<double> one_sided_stretching(int cells, double first);

}  // namespace rollsim::grid
