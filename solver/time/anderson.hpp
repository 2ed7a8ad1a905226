// SPDX-License-Identifier: MIT
// Anderson acceleration of a fixed-point iteration x <- G(x) (Anderson 1965; Walker and Ni 2011,
// the "type II" form): of the last `depth` differences of the images g = G(x) and of the
// residuals f = g - x, the combination whose residual differences cancel the newest f best in
// least squares is taken off the newest image. On a linear iteration it is GMRES in disguise,
// which is why it helps the inner cycles of dual time on the `paper` grid: their error there
// is a few weakly damped, oscillating modes (of the leading-edge vortices) that the W cycle
// alone takes tens of cycles to damp.
//
// The vectors are the whole fine-grid state, so the cost is memory traffic: each mix makes one
// pass over the differences for the new row of their Gram matrix and one for the combination
// (2 depth + 12 vectors read or written in all); the projections of the newest residual are
// updated from the Gram row instead of recomputed. Sums run in fixed chunks, so the result is
// the same on any number of threads.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rollsim::time {

class AndersonMixing {
 public:
  explicit AndersonMixing(int depth);

  // Forgets the iterates (a new fixed-point problem).
  void reset();
  // The next iterate after x, whose image is g, given in place of g: g itself the first time
  // after a reset, then g less the least-squares combination of the image differences.
  void mix(const Eigen::VectorXd& x, Eigen::VectorXd& g);
  // The combination's coefficients of the last mix (empty after a reset or a first mix).
  const Eigen::VectorXd& coefficients() const { return gamma_; }

 private:
  int depth_;
  int stored_ = 0;                   // differences held, at most depth_
  int newest_ = -1;                  // slot of the newest difference in the ring
  std::vector<Eigen::VectorXd> dF_;  // f_{k+1} - f_k
  std::vector<Eigen::VectorXd> dG_;  // g_{k+1} - g_k
  Eigen::MatrixXd gram_;             // dF_a . dF_b
  Eigen::VectorXd projection_;       // dF_a . f_k of the newest f_k
  Eigen::VectorXd gamma_;
  Eigen::VectorXd f_last_;
  Eigen::VectorXd g_last_;
  bool started_ = false;
};

}  // namespace rollsim::time
