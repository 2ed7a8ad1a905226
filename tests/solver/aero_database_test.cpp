// SPDX-License-Identifier: MIT
// The aerodynamic database on the tiny grid: the sweeps are mirror images of each other, the
// table reduces the points as its formula says, points keep every breakdown criterion, a
// resumed builder continues bit for bit, the files read back exactly (older ones without the
// criteria besides the primary one too) and refuse damage, and the forced oscillation
// identifies a damping that the free decay confirms.
#include "flow/aero_database.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "flow/steady.hpp"
#include "io/aero_database_hdf5.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "scratch_files.hpp"

namespace rollsim::flow {
namespace {

using testing::corrupt_dataset;
using testing::expect_runtime_error_naming;
using testing::ScratchDirectory;

// phi -5 and 5 at delta -5, 0, 5 on the tiny grid; a forced oscillation of a dozen steps per
// period with few inner cycles.
CaseSpec tiny_database_case() {
  CaseSpec spec;
  spec.grid.preset = "tiny";
  spec.steady.max_cycles = 200;
  spec.steady.residual_drop = 5.0;
  spec.time.dtau = 1.0;
  spec.time.inner_max_cycles = 4;
  spec.database.phi_min_deg = -5.0;
  spec.database.phi_max_deg = 5.0;
  spec.database.phi_step_deg = 10.0;
  spec.database.delta_deg = {-5.0, 0.0, 5.0};
  spec.database.damping_reduced_frequency = 0.5;
  spec.database.damping_periods = 2;
  return spec;
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

// Every number of a point, as bits (== would take -0 for 0), a missing breakdown as a flag.
std::vector<std::uint64_t> point_bits(const DatabasePoint& p) {
  const ForceCoefficients& f = p.forces;
  std::vector<std::uint64_t> b = {p.up,
                                  bits(p.delta_deg),
                                  bits(p.phi_deg),
                                  bits(f.CL),
                                  bits(f.CD),
                                  bits(f.CY),
                                  bits(f.port.CL),
                                  bits(f.port.Cl),
                                  bits(f.starboard.CL),
                                  bits(f.starboard.Cl),
                                  static_cast<std::uint64_t>(p.cycles),
                                  bits(p.residual_drop_orders),
                                  p.converged};
  for (int n = 0; n < 3; ++n) b.insert(b.end(), {bits(f.body_force[n]), bits(f.moment[n])});
  for (const PointBreakdownField& field : kPointBreakdownFields) {
    const std::optional<double>& x = breakdown_field(p, field);
    b.insert(b.end(), {x.has_value(), bits(x.value_or(0.0))});
  }
  return b;
}

void expect_same_points(const std::vector<DatabasePoint>& a, const std::vector<DatabasePoint>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(point_bits(a[i]), point_bits(b[i])) << "point " << i;
  }
}

bool same_cells(const Array3<Cons>& a, const Array3<Cons>& b) {
  return a.ni() == b.ni() && a.nj() == b.nj() && a.nk() == b.nk() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size() * sizeof(Cons)) == 0);
}

const DatabasePoint& point(const AeroDatabase& db, bool up, double delta, double phi) {
  const auto p = std::find_if(db.points.begin(), db.points.end(), [&](const DatabasePoint& q) {
    return q.up == up && q.delta_deg == delta && q.phi_deg == phi;
  });
  if (p == db.points.end()) throw std::logic_error("no such point");
  return *p;
}

// The steady points only: the damping is tested on its own below.
AeroDatabase steady_points(const CaseSpec& spec) {
  DatabaseBuilder b(spec);
  while (b.items_done() + 1 < b.items_total()) b.next();
  return b.result();
}

// The wing mirrored in its symmetry plane y = 0 is the wing at -phi with -delta, and the sweep
// upwards mirrored is the sweep downwards; C_l changes sign. The mirrored sweeps start from
// different solutions (the up sweep from the free stream at phi_min, the down sweep from the up
// sweep's at phi_max), so they agree to the convergence of the steady solutions, not exactly.
TEST(AeroDatabase, SweepsUpAndDownAreMirrorImages) {
  const AeroDatabase db = steady_points(tiny_database_case());
  ASSERT_EQ(db.points.size(), 12u);
  double scale = 0.0;
  for (const DatabasePoint& p : db.points) {
    EXPECT_TRUE(p.converged) << p.phi_deg << " " << p.delta_deg;
    scale = std::max(scale, std::abs(p.forces.Cl()));
  }
  ASSERT_GT(scale, 1e-3);
  for (double delta : db.delta_deg) {
    for (double phi : db.phi_deg) {
      SCOPED_TRACE("phi " + std::to_string(phi) + ", delta " + std::to_string(delta));
      const DatabasePoint& up = point(db, true, delta, phi);
      const DatabasePoint& down = point(db, false, -delta, -phi);
      EXPECT_NEAR(up.forces.Cl(), -down.forces.Cl(), 1e-4 * scale);
      EXPECT_NEAR(up.forces.CL, down.forces.CL, 1e-4 * up.forces.CL);
    }
  }
  // A positive deflection rolls starboard up (testcase.md 1); a wing rolled starboard up with
  // its vortices intact rolls back.
  EXPECT_GT(point(db, true, 5.0, -5.0).forces.Cl(), 0.0);
  EXPECT_LT(point(db, true, 0.0, 5.0).forces.Cl(), 0.0);
  // The down sweep begins at the up sweep's solution at phi_max.
  DatabasePoint turn = point(db, true, 0.0, 5.0);
  turn.up = false;
  EXPECT_EQ(point_bits(turn), point_bits(point(db, false, 0.0, 5.0)));
}

// A database of made-up coefficients, C_l quadratic in delta so that the slope formula is seen.
AeroDatabase synthetic_database() {
  AeroDatabase db;
  db.alpha_deg = 17.0;
  db.mach = 0.5;
  db.phi_deg = {-10.0, 0.0, 10.0};
  db.delta_deg = {0.0, -5.0, 2.5, 5.0};
  for (bool up : {true, false}) {
    for (double delta : db.delta_deg) {
      for (double phi : db.phi_deg) {
        DatabasePoint p;
        p.up = up;
        p.delta_deg = delta;
        p.phi_deg = phi;
        p.forces.moment[0] = (up ? 1e-3 : -2e-3) * phi + 0.02 * delta + 3e-4 * delta * delta;
        db.points.push_back(p);
      }
    }
  }
  db.damping = RollDamping{};
  db.damping->clp = -0.09;
  return db;
}

TEST(AeroDatabase, TableHoldsClAtNeutralElevonsAndTheLeastSquaresSlope) {
  const AeroDatabase db = synthetic_database();
  const dynamics::AeroTable t = table_of(db);
  EXPECT_EQ(t.alpha_deg, 17.0);
  EXPECT_EQ(t.mach, 0.5);
  EXPECT_EQ(t.phi_deg, db.phi_deg);
  EXPECT_EQ(t.clp, -0.09);
  ASSERT_EQ(t.up.cl.size(), 3u);
  ASSERT_EQ(t.down.cl_delta.size(), 3u);
  const double rad = std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < db.phi_deg.size(); ++i) {
    const double phi = db.phi_deg[i];
    EXPECT_EQ(t.up.cl[i], point(db, true, 0.0, phi).forces.Cl());
    EXPECT_EQ(t.down.cl[i], point(db, false, 0.0, phi).forces.Cl());
    // sum d (C_l(d) - C_l(0)) / sum d^2 with C_l(d) - C_l(0) = 0.02 d + 3e-4 d^2 (d in degrees)
    const double slope_per_deg = 0.02 + 3e-4 * (-125.0 + 15.625 + 125.0) / (25.0 + 6.25 + 25.0);
    EXPECT_NEAR(t.up.cl_delta[i], slope_per_deg / rad, 1e-12);
    EXPECT_NEAR(t.down.cl_delta[i], slope_per_deg / rad, 1e-12);
  }

  AeroDatabase missing_point = db;
  missing_point.points.pop_back();
  EXPECT_THROW(table_of(missing_point), std::invalid_argument);
  AeroDatabase no_damping = db;
  no_damping.damping.reset();
  EXPECT_THROW(table_of(no_damping), std::invalid_argument);
}

// Two deflections, loosely converged: enough for a state mid-sweep and for the restart to be
// dropped between deflections.
CaseSpec resume_case() {
  CaseSpec spec = tiny_database_case();
  spec.steady.max_cycles = 40;
  spec.database.delta_deg = {0.0, 5.0};
  return spec;
}

// Half the items, the state through a checkpoint file, a new builder from it, the rest: the
// same database as without the break, bit for bit, damping included.
TEST(AeroDatabase, ResumedBuilderContinuesBitForBit) {
  const CaseSpec spec = resume_case();
  DatabaseBuilder straight(spec);
  ASSERT_EQ(straight.items_total(), 9);
  while (!straight.finished()) straight.next();

  DatabaseBuilder first(spec);
  for (int n = 0; n < 5; ++n) first.next();  // into the second deflection's up sweep
  ASSERT_GT(first.state().restart.size(), 0u);
  const ScratchDirectory dir;
  const std::string path = dir.file("checkpoint.h5");
  io::write_database_checkpoint(path, {"{}", "fingerprint", "run"}, first.state());
  DatabaseBuilder second = DatabaseBuilder::resume(spec, io::read_database_checkpoint(path).state);
  EXPECT_EQ(second.items_done(), 5);
  while (!second.finished()) second.next();

  expect_same_points(straight.result().points, second.result().points);
  ASSERT_TRUE(straight.state().damping.has_value());
  EXPECT_EQ(straight.state().damping, second.state().damping);
  EXPECT_EQ(bits(straight.state().damping->clp), bits(second.state().damping->clp));
  EXPECT_EQ(straight.state().restart.size(), 0u);
  EXPECT_THROW(second.next(), std::logic_error);
}

// A point keeps each criterion of the breakdown in its own solution, side by side. The tiny grid
// resolves no breakdown by any criterion; the medium one, rolled 20 deg, has the core of one
// side decelerate over the wing and the other not, so a lost criterion or a swap would show.
TEST(AeroDatabase, PointsKeepEveryBreakdownCriterionOfTheirSolution) {
  CaseSpec spec = tiny_database_case();
  spec.grid.preset = "medium";
  spec.steady.max_cycles = 50;  // the deceleration shows after about 40
  spec.database.phi_min_deg = -20.0;
  spec.database.phi_max_deg = 20.0;
  spec.database.phi_step_deg = 40.0;
  spec.database.delta_deg = {0.0};
  DatabaseBuilder b(spec);
  b.next();
  const DatabasePoint& p = b.state().points.back();
  ASSERT_EQ(p.phi_deg, -20.0);
  CaseSpec at_point = spec;
  at_point.steady.phi_deg = p.phi_deg;
  at_point.steady.delta_deg = p.delta_deg;
  SteadySolver solver(at_point);
  solver.set_state(b.state().restart);
  const VortexBreakdown expected = solver.breakdown();
  EXPECT_EQ(p.breakdown_port, expected.port.criteria);
  EXPECT_EQ(p.breakdown_starboard, expected.starboard.criteria);
  EXPECT_TRUE(expected.port.criteria.deceleration_x || expected.starboard.criteria.deceleration_x);
  EXPECT_NE(expected.port.criteria, expected.starboard.criteria);
}

TEST(AeroDatabase, ResumeRefusesAStateOfAnotherCase) {
  const CaseSpec spec = resume_case();
  DatabaseBuilder::State state;
  state.points.resize(1);
  state.points[0].phi_deg = 5.0;  // the first item is at phi_min = -5
  state.restart = Array3<Cons>(2, 2, 2, Cons());
  EXPECT_THROW(DatabaseBuilder::resume(spec, state), std::invalid_argument);
  state.points[0].phi_deg = -5.0;
  EXPECT_NO_THROW(DatabaseBuilder::resume(spec, state));
  state.restart = {};  // mid-sweep, the next point needs its neighbour's solution
  EXPECT_THROW(DatabaseBuilder::resume(spec, state), std::invalid_argument);
}

TEST(AeroDatabase, SettingsOutOfRangeAreRefusedNamingTheField) {
  CaseSpec spec = resume_case();
  spec.database.phi_step_deg = 3.0;
  try {
    DatabaseBuilder b(spec);
    ADD_FAILURE() << "phi_step_deg 3 into 10 deg was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("database.phi_step_deg: ", 0), 0u) << e.what();
  }
  spec = resume_case();
  spec.database.damping_reduced_frequency = 2.0;  // 3 steps of dtau 1 per period
  try {
    DatabaseBuilder b(spec);
    ADD_FAILURE() << "3 steps per period were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("database.damping_reduced_frequency: ", 0), 0u)
        << e.what();
  }
}

double random_double(std::mt19937_64& rng) {
  for (;;) {
    const double value = std::bit_cast<double>(rng());
    if (std::isfinite(value)) return value;
  }
}

// Every number random, every optional both set and not.
DatabaseBuilder::State synthetic_state(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto r = [&] { return random_double(rng); };
  DatabaseBuilder::State s;
  for (int n = 0; n < 7; ++n) {
    DatabasePoint p;
    p.up = n % 2 == 0;
    p.delta_deg = r();
    p.phi_deg = r();
    p.forces.body_force = {r(), r(), r()};
    p.forces.moment = {r(), r(), r()};
    p.forces.CL = r();
    p.forces.CD = r();
    p.forces.CY = r();
    p.forces.port = {r(), r()};
    p.forces.starboard = {r(), r()};
    p.cycles = static_cast<int>(rng() % 100000);
    p.residual_drop_orders = r();
    p.converged = n % 3 == 0;
    // Each field present in some points and absent in others, each field in other points.
    for (std::size_t k = 0; k < std::size(kPointBreakdownFields); ++k) {
      if ((n + k) % 3 != 0) breakdown_field(p, kPointBreakdownFields[k]) = r();
    }
    s.points.push_back(p);
  }
  s.restart = Array3<Cons>(9, 16, 6, Cons());
  for (Cons& c : s.restart) {
    for (int v = 0; v < 5; ++v) c[v] = r();
  }
  RollDamping d;
  d.clp = r();
  d.cl0 = r();
  d.cl_phi = r();
  d.r_squared = r();
  d.samples = 123;
  d.predicted_frequency = r();
  d.clp_free_decay = r();
  d.free_decay_fit = dynamics::DampedFit{r(), r(), r(), r(), r(), r(), r(), r(), r(), 17};
  s.damping = d;
  return s;
}

TEST(AeroDatabaseFiles, CheckpointReadsBackBitForBitAndRefusesDamage) {
  const ScratchDirectory dir;
  const std::string path = dir.file("checkpoint.h5");
  const io::CheckpointMeta meta{"{\"name\": \"db\"}", "f1ng3rpr1nt", "run 7"};
  const DatabaseBuilder::State state = synthetic_state(7);
  io::write_database_checkpoint(path, meta, state);
  const io::DatabaseCheckpoint c = io::read_database_checkpoint(path);
  EXPECT_EQ(c.meta, meta);
  expect_same_points(c.state.points, state.points);
  EXPECT_TRUE(same_cells(c.state.restart, state.restart));
  EXPECT_EQ(c.state.damping, state.damping);

  // At a sweep start: no restart, no damping yet, no fit.
  DatabaseBuilder::State start = state;
  start.restart = {};
  start.damping->free_decay_fit.reset();
  start.damping->clp_free_decay.reset();
  start.damping->predicted_frequency.reset();
  io::write_database_checkpoint(path, meta, start);
  const io::DatabaseCheckpoint s = io::read_database_checkpoint(path);
  EXPECT_EQ(s.state.restart.size(), 0u);
  EXPECT_EQ(s.state.damping, start.damping);
  start.damping.reset();
  io::write_database_checkpoint(path, meta, start);
  EXPECT_FALSE(io::read_database_checkpoint(path).state.damping.has_value());

  io::write_database_checkpoint(path, meta, state);
  corrupt_dataset(path, "/restart");
  expect_runtime_error_naming([&] { io::read_database_checkpoint(path); }, path, "/restart");
}

TEST(AeroDatabaseFiles, DatabaseReadsBackExactlyWithItsTableAndRefusesDamage) {
  const ScratchDirectory dir;
  const std::string path = dir.file("database.h5");
  AeroDatabase db = synthetic_database();
  db.points[4].breakdown_port = {0.625, 0.5, std::nullopt, 0.75};
  db.points[5].breakdown_starboard = {std::nullopt, 0.25, 0.375, std::nullopt};
  db.damping->free_decay_fit = dynamics::DampedFit{};
  db.damping->clp_free_decay = -0.087;
  io::write_aero_database(path, db, "{\"case\": 1}");
  const io::AeroDatabaseFile f = io::read_aero_database(path);
  EXPECT_EQ(f.case_json, "{\"case\": 1}");
  EXPECT_EQ(f.database.alpha_deg, db.alpha_deg);
  EXPECT_EQ(f.database.mach, db.mach);
  EXPECT_EQ(f.database.phi_deg, db.phi_deg);
  EXPECT_EQ(f.database.delta_deg, db.delta_deg);
  expect_same_points(f.database.points, db.points);
  EXPECT_EQ(f.database.damping, db.damping);

  // The table as a reader without rollsim's types sees it.
  const dynamics::AeroTable t = table_of(db);
  const io::Hdf5File h = io::Hdf5File::open_read_only(path);
  std::vector<hsize_t> shape;
  EXPECT_EQ(h.read_dataset("/table/phi_deg", shape), t.phi_deg);
  EXPECT_EQ(h.read_dataset("/table/up/cl", shape), t.up.cl);
  EXPECT_EQ(h.read_dataset("/table/down/cl_delta", shape), t.down.cl_delta);
  EXPECT_EQ(h.read_double_attribute("/table", "clp"), t.clp);
  EXPECT_EQ(h.read_string_attribute("/", "kind"), "aero-database");
  EXPECT_TRUE(std::isnan(h.read_dataset("/points/breakdown_port_x", shape)[0]));
  EXPECT_EQ(h.read_dataset("/points/breakdown_port_x", shape)[4], 0.625);
  EXPECT_EQ(h.read_dataset("/points/breakdown_port_deceleration_x", shape)[4], 0.5);
  EXPECT_TRUE(std::isnan(h.read_dataset("/points/breakdown_port_total_pressure_x", shape)[4]));
  EXPECT_EQ(h.read_dataset("/points/breakdown_port_helicity_x", shape)[4], 0.75);
  EXPECT_EQ(h.read_dataset("/points/breakdown_starboard_total_pressure_x", shape)[5], 0.375);

  AeroDatabase incomplete = db;
  incomplete.damping.reset();
  EXPECT_THROW(io::write_aero_database(dir.file("incomplete.h5"), incomplete, "{}"),
               std::invalid_argument);
  // A checkpoint is not a database.
  io::write_database_checkpoint(dir.file("checkpoint.h5"), {}, synthetic_state(3));
  expect_runtime_error_naming([&] { io::read_aero_database(dir.file("checkpoint.h5")); },
                              dir.file("checkpoint.h5"));

  corrupt_dataset(path, "/points/Cl");
  expect_runtime_error_naming([&] { io::read_aero_database(path); }, path, "/points/Cl");
}

// What a file from before points kept the four criteria holds: the primary ones only.
void remove_secondary_criteria(const std::string& path) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0) << path;
  for (const PointBreakdownField& field : kPointBreakdownFields) {
    if (is_primary(field)) continue;
    const std::string name = std::string("/points/") + field.name;
    EXPECT_GE(H5Ldelete(file, name.c_str(), H5P_DEFAULT), 0) << name;
  }
  H5Fclose(file);
}

// Only the primary criterion, as the file had it; the others none.
std::vector<DatabasePoint> with_primary_criteria_only(std::vector<DatabasePoint> points) {
  for (DatabasePoint& p : points) {
    for (const PointBreakdownField& field : kPointBreakdownFields) {
      if (!is_primary(field)) breakdown_field(p, field).reset();
    }
  }
  return points;
}

TEST(AeroDatabaseFiles, FilesWrittenBeforeTheFourCriteriaReadWithTheOthersNone) {
  const ScratchDirectory dir;
  AeroDatabase db = synthetic_database();
  db.points[1].breakdown_port = {0.5, 0.25, 0.375, 0.625};
  db.points[2].breakdown_starboard = {0.75, 0.5, std::nullopt, 0.875};
  const std::string database = dir.file("database.h5");
  io::write_aero_database(database, db, "{}");
  remove_secondary_criteria(database);
  const std::vector<DatabasePoint> read = io::read_aero_database(database).database.points;
  ASSERT_EQ(read.size(), db.points.size());
  EXPECT_EQ(read[1].breakdown_port,
            (BreakdownCriteria{0.5, std::nullopt, std::nullopt, std::nullopt}));
  EXPECT_EQ(read[2].breakdown_starboard,
            (BreakdownCriteria{0.75, std::nullopt, std::nullopt, std::nullopt}));
  expect_same_points(read, with_primary_criteria_only(db.points));

  const std::string checkpoint = dir.file("checkpoint.h5");
  const DatabaseBuilder::State state = synthetic_state(11);
  io::write_database_checkpoint(checkpoint, {}, state);
  remove_secondary_criteria(checkpoint);
  expect_same_points(io::read_database_checkpoint(checkpoint).state.points,
                     with_primary_criteria_only(state.points));

  // The primary criterion is no newer field: a file without it is damaged.
  io::write_aero_database(database, db, "{}");
  const hid_t file = H5Fopen(database.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  EXPECT_GE(H5Ldelete(file, "/points/breakdown_starboard_x", H5P_DEFAULT), 0);
  H5Fclose(file);
  expect_runtime_error_naming(
      [&] { io::read_aero_database(database); }, database, "/points/breakdown_starboard_x");
}

// The damping item alone: a state whose steady points are done (their values play no part).
TEST(AeroDatabase, ForcedOscillationDampsAndTheFreeDecayAgrees) {
  CaseSpec spec = tiny_database_case();
  spec.time.inner_max_cycles = 20;  // converged steps: fewer cycles bias C_lp by 20 %
  spec.database.delta_deg = {0.0};
  spec.database.damping_reduced_frequency = 0.2;  // about the wing's natural frequency
  DatabaseBuilder::State done;
  for (bool up : {true, false}) {
    for (double phi : {up ? -5.0 : 5.0, up ? 5.0 : -5.0}) {
      DatabasePoint p;
      p.up = up;
      p.phi_deg = phi;
      done.points.push_back(p);
    }
  }
  DatabaseBuilder b = DatabaseBuilder::resume(spec, done);
  ASSERT_EQ(b.items_done() + 1, b.items_total());
  b.next();
  ASSERT_TRUE(b.finished());
  const RollDamping& d = *b.state().damping;
  std::printf(
      "C_lp %.5f (R^2 %.4f, %d samples), C_l,phi %.5f; free decay C_lp %.5f (%.1f %% off), "
      "omega %.4f, predicted %.4f\n",
      d.clp,
      d.r_squared,
      d.samples,
      d.cl_phi,
      d.clp_free_decay.value_or(NAN),
      100.0 * (d.clp_free_decay.value_or(NAN) / d.clp - 1.0),
      d.free_decay_fit ? d.free_decay_fit->frequency : NAN,
      d.predicted_frequency.value_or(NAN));
  EXPECT_LT(d.clp, 0.0);
  EXPECT_GT(d.r_squared, 0.98);
  EXPECT_LT(d.cl_phi, 0.0);  // phi = 0 is a stable equilibrium
  EXPECT_GT(d.samples, 25);
  ASSERT_TRUE(d.clp_free_decay.has_value());
  EXPECT_LT(*d.clp_free_decay, 0.0);
  EXPECT_NEAR(*d.clp_free_decay, d.clp, 0.15 * std::abs(d.clp));
  ASSERT_TRUE(d.predicted_frequency.has_value());
  EXPECT_NEAR(d.free_decay_fit->frequency, *d.predicted_frequency, 0.05 * *d.predicted_frequency);
}

}  // namespace
}  // namespace rollsim::flow
