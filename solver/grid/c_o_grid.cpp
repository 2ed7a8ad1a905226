// SPDX-License-Identifier: MIT
#include "grid/c_o_grid.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "grid/body.hpp"
#include "grid/smooth_step.hpp"
#include "grid/stretching.hpp"

namespace rollsim::grid {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
// Decay length, away from the body, of the correction from the reference body to the real one
// (plate thickness, the sting above the junction): a few sting radii, long compared with the
// correction (below 0.02), so the levels stay ordered.
constexpr double kBodyCorrectionDecay = 0.25;
// Clustering exponent of the body nodes towards the wing-sting junction (see station_angles).
constexpr double kJunctionClustering = 1.5;
// Level distance over which the grid lines relax from the body distribution to uniform angles:
// about two trailing-edge half-spans.
constexpr double kJunctionSpreadDecay = 1.0;

// Half-span of the flat reference plate of the cross-section at station x: the wing span on the
// wing, the trailing-edge span along the wake cut.
double reference_half_span(double x) { return x <= 1.0 ? wing_half_span(x) : kWingHalfSpan; }

// Radius of the reference body's circle: the span of the real wing-sting junction, where the
// sting circle (radius r) reaches the flat section's thickness h0 (near the root the thickness
// does not vary with y). Zero until the sting emerges from the wing at x = 0.634; equal to the
// sting radius behind the trailing edge. The real body differs from the reference body only by
// the plate thickness and the sting above the junction, a small correction.
double reference_radius(double x) {
  const double r = sting_radius(x);
  const double h0 = wing_half_thickness(x, 0.0);
  if (h0 == 0.0) return r;  // exactly, so the wake cut starts on the sting
  return r > h0 ? std::sqrt(r * r - h0 * h0) : 0.0;
}

// Half-span s' = s + r^2 / s in the zeta plane, where plate (span s) and sting circle (radius r)
// together are a flat plate.
double zeta_half_span(double s, double r) { return s > 0.0 ? s + r * r / s : 0.0; }

// Elliptic angle (from the tip) of the wing-sting junction of the zero-thickness reference body:
// sigma = r maps to zeta = 2 r.
double junction_angle(double s, double r) {
  const double sz = zeta_half_span(s, r);
  return sz > 0.0 ? std::acos(std::min(1.0, 2.0 * r / sz)) : kHalfPi;
}

// Sting cells per quadrant: the share of the junction angle at the trailing edge.
int sting_cells(int quadrant) {
  const double nu_c = junction_angle(kWingHalfSpan, reference_radius(1.0));
  const int n = static_cast<int>(std::lround(quadrant * (kHalfPi - nu_c) / kHalfPi));
  return std::clamp(n, 1, quadrant - 1);
}

// Inverse of zeta = sigma + r^2 / sigma outside the circle |sigma| >= r.
std::complex<double> inverse_wing_body_map(std::complex<double> zeta, double r) {
  if (r == 0.0) return zeta;
  const std::complex<double> w = std::sqrt(zeta * zeta - 4.0 * r * r);
  const std::complex<double> a = 0.5 * (zeta + w);
  const std::complex<double> b = 0.5 * (zeta - w);
  return std::abs(a) >= std::abs(b) ? a : b;
}

// A point of the zero-thickness reference body (plate plus circle) and its elliptic angle nu
// about the zeta-plane plate (0 at the tip, pi/2 on the upper symmetry plane).
struct ReferencePoint {
  double nu;
  double y;
  double z;
};

// Reference-body point of elliptic angle nu.
ReferencePoint reference_point(double nu, bool on_symmetry_plane, double sz, double r) {
  const double zeta = on_symmetry_plane ? 0.0 : sz * std::cos(nu);
  if (zeta >= 2.0 * r) return {nu, 0.5 * (zeta + std::sqrt(zeta * zeta - 4.0 * r * r)), 0.0};
  const double y = 0.5 * zeta;
  return {nu, y, std::sqrt(std::max(0.0, r * r - y * y))};
}

// The elliptic angles nu_n of the body nodes of one station, n = 0 (tip) to q (upper symmetry
// plane); the grid line of node n leaves the body at the reference point of nu_n. Without the
// sting they are uniform (cosine clustering at the sharp edge). Where the sting has emerged
// they are blended, with weight `snap`, into two segments meeting at the wing-sting junction,
// plate (n <= q - n_sting) and circle, each clustered towards the junction as (distance in
// nu)^p: the map zeta = sigma + r^2 / sigma opens the concave corner into a straight line, so
// nodes uniform in nu would be sparse at the corner (p = 1, spacing ~ sqrt) and nodes uniform
// on the body would make cells long and thin along the corner's bisector (p = 2). At snap = 1
// (trailing edge and wake) node q - n_sting is exactly on the junction, where the wake cut
// ends.
std::vector<double> station_angles(double x, int q, int n_sting, double snap) {
  const double nu_c = junction_angle(reference_half_span(x), reference_radius(x));
  const int n_plate = q - n_sting;
  std::vector<double> nu(q + 1);
  for (int n = 0; n <= q; ++n) {
    const double uniform = kHalfPi * n / q;
    double split;
    if (n <= n_plate) {
      const double t = static_cast<double>(n_plate - n) / n_plate;  // 0 at the junction
      split = nu_c * (1.0 - std::pow(t, kJunctionClustering));
    } else {
      const double t = static_cast<double>(n - n_plate) / n_sting;  // 0 at the junction
      split = nu_c + (kHalfPi - nu_c) * std::pow(t, kJunctionClustering);
    }
    nu[n] = (1.0 - snap) * uniform + snap * split;
  }
  nu[0] = 0.0;
  nu[q] = kHalfPi;
  return nu;
}

struct Vec2 {
  double y, z;
};

// One station's nodes in the canonical quadrant (starboard, upper: y >= 0, z >= 0), indexed
// [k][n]; X is the node's x coordinate.
struct QuadrantNode {
  double x, y, z;
};

std::vector<QuadrantNode> station_quadrant(
    double x_wall, const std::vector<double>& level_tau, int q, int n_sting, double snap) {
  const int nk = static_cast<int>(level_tau.size());
  const double tau_far = level_tau.back();
  const double sigma = std::sqrt(2.0 * x_wall);
  const double s = reference_half_span(x_wall);
  const double r = reference_radius(x_wall);
  const std::vector<double> nu = station_angles(x_wall, q, n_sting, snap);
  const int n_junction = snap == 1.0 ? q - n_sting : -1;

  // Body nodes: the reference point of each angle carried onto the real body: vertically on
  // the plate (adding the thickness), and on the circle by angle, from the junction (angle
  // alpha_c on the sting, 0 on the reference circle) to the symmetry plane, so that the
  // correction varies smoothly along the body. It is faded out off the body.
  const double sz0 = zeta_half_span(s, r);
  const double sting = sting_radius(x_wall);
  const double alpha_c =
      r > 0.0 ? std::atan2(std::sqrt(std::max(0.0, sting * sting - r * r)), r) : kHalfPi;
  std::vector<Vec2> wall(q + 1);
  std::vector<Vec2> correction(q + 1);
  for (int n = 0; n <= q; ++n) {
    // The tip is exactly the sharp edge; the junction node ends the wake cut, exactly on the
    // corner so that both sides of the cut coincide.
    ReferencePoint foot = reference_point(nu[n], n == q, sz0, r);
    if (n == 0) foot = {0.0, s, 0.0};
    if (n == n_junction) foot = {nu[n], r, 0.0};
    if (foot.z > 0.0) {
      const double alpha = n == q ? kHalfPi : std::atan2(foot.z, foot.y);
      const double real = alpha_c + (kHalfPi - alpha_c) * alpha / kHalfPi;
      wall[n] = {n == q ? 0.0 : sting * std::cos(real), sting * std::sin(real)};
    } else {
      wall[n] = {foot.y, body_half_height(x_wall, foot.y)};
    }
    correction[n] = {wall[n].y - foot.y, wall[n].z - foot.z};
  }

  std::vector<QuadrantNode> out(static_cast<std::size_t>(nk) * (q + 1));
  for (int k = 0; k < nk; ++k) {
    const double tau = level_tau[k];
    const double d = sigma * tau;
    // Towards the far field the reference body fades so that the outer level is a circle.
    const double fade = (tau / tau_far) * (tau / tau_far);
    const double rk = r * (1.0 - fade);
    const double sz = zeta_half_span(s, rk);
    const double semi_major = std::sqrt(sz * sz * (1.0 - fade) + d * d);
    const double decay = smooth_decay(d / kBodyCorrectionDecay);
    const double spread = smooth_decay(d / kJunctionSpreadDecay);
    for (int n = 0; n <= q; ++n) {
      double y = wall[n].y;
      double z = wall[n].z;
      if (k > 0) {
        // Away from the body the lines relax to uniform angles, so that stations whose body
        // distributions differ (the junction blend) do not twist the outer grid.
        const double uniform = kHalfPi * n / q;
        const double angle = uniform + (nu[n] - uniform) * spread;
        const double c = n == q ? 0.0 : std::cos(angle);
        const double sn = n == 0 ? 0.0 : std::sin(angle);
        const std::complex<double> p =
            inverse_wing_body_map(std::complex<double>(semi_major * c, d * sn), rk);
        y = n == q ? 0.0 : p.real() + correction[n].y * decay;
        z = p.imag() + correction[n].z * decay;
      }
      out[static_cast<std::size_t>(k) * (q + 1) + n] = {x_wall - 0.5 * tau * tau, y, z};
    }
  }
  return out;
}

}  // namespace

double CoGrid::level_distance(int i, int k) const {
  return std::sqrt(2.0 * station_x[i]) * level_tau[k];
}

CoGridTopology c_o_topology(const GridSpec& spec) {
  validate(spec);
  CoGridTopology t;
  t.ni = spec.ni;
  t.nj = spec.nj;
  t.nk = spec.nk;
  t.i_trailing_edge = spec.ni_wing - 1;
  t.quadrant = (spec.nj - 1) / 4;
  t.cut_cells = t.quadrant - sting_cells(t.quadrant);
  return t;
}

CoGrid generate_c_o_grid(const GridSpec& spec) {
  CoGrid g;
  g.spec = spec;
  g.topology = c_o_topology(spec);
  const CoGridTopology& t = g.topology;

  // Stations: clustered at apex and trailing edge on the wing, growing through the wake.
  const int wing_cells = spec.ni_wing - 1;
  const double te_spacing = spec.trailing_edge_spacing / wing_cells;
  g.station_x = two_sided_stretching(wing_cells, spec.apex_spacing / wing_cells, te_spacing);
  const int wake_cells = spec.ni - spec.ni_wing;
  const std::vector<double> wake =
      one_sided_stretching(wake_cells, std::min(0.5, te_spacing / spec.wake_length));
  for (int n = 1; n <= wake_cells; ++n) g.station_x.push_back(1.0 + spec.wake_length * wake[n]);

  // Levels: x = -tau^2 / 2 on the upstream axis, so tau_far reaches the far-field distance;
  // at the trailing edge (sigma = sqrt 2) the first level is wall_spacing off the body.
  const double tau_far = std::sqrt(2.0 * spec.farfield_upstream);
  const double first = std::min(0.5, spec.wall_spacing / std::numbers::sqrt2 / tau_far);
  g.level_tau = one_sided_stretching(spec.nk - 1, first);
  for (double& tau : g.level_tau) tau *= tau_far;

  g.nodes = Array3<Vec3>(spec.ni, spec.nj, spec.nk, Vec3::Zero());
  const int q = t.quadrant;
  const int n_sting = q - t.cut_cells;
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < spec.ni; ++i) {
    const double x = g.station_x[i];
    const double snap = smooth_step((x - spec.junction_blend_start) /
                                    (spec.junction_blend_end - spec.junction_blend_start));
    const std::vector<QuadrantNode> quad = station_quadrant(x, g.level_tau, q, n_sting, snap);
    for (int k = 0; k < spec.nk; ++k) {
      for (int n = 0; n <= q; ++n) {
        const QuadrantNode& p = quad[static_cast<std::size_t>(k) * (q + 1) + n];
        // The four quadrants are exact mirror images, so symmetry and O closure hold bitwise.
        g.nodes(i, 3 * q - n, k) = Vec3(p.x, p.y, p.z);
        g.nodes(i, 3 * q + n, k) = Vec3(p.x, p.y, -p.z);
        g.nodes(i, q + n, k) = Vec3(p.x, -p.y, p.z);
        g.nodes(i, q - n, k) = Vec3(p.x, -p.y, -p.z);
      }
    }
  }
  return g;
}

}  // namespace rollsim::grid
