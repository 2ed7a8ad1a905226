// SPDX-License-Identifier: MIT
// A case: everything that defines one simulation, as plain aggregates whose default member
// initialisers are the defaults of testcase.md. The JSON keys are the member names, grouped as
// the structs nest (grid.preset, numerics.dissipation.vis4, ...); case/case_json.cpp is the only
// place that reads or writes them, and validate() below the only place that checks ranges.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/aero_table.hpp"

namespace rollsim {

struct GridSettings {                      // case key: grid
  std::string preset = "paper";            // fine | paper | medium | coarse | tiny (grid_spec)
  std::optional<std::array<int, 3>> dims;  // points (ni, nj, nk) overriding the preset's
  double farfield_upstream = 8.0;          // far field distance upstream of the apex [c_r]
  double wake_length = 8.0;                // outflow distance behind the trailing edge [c_r]

  bool operator==(const GridSettings&) const = default;
};

struct FlowSettings {       // case key: flow
  double mach = 0.5;        // free-stream Mach number, subsonic: in (0, 1)
  double alpha_deg = 17.0;  // angle of attack of the roll axis [deg], in [-45, 45]
  double gamma = 1.4;       // ratio of specific heats

  bool operator==(const FlowSettings&) const = default;
};

enum class SchemeKind { kJst, kRoeMuscl, kJstMatrix };  // "jst", "roe-muscl", "jst-matrix"

struct Dissipation {  // case key: numerics.dissipation (testcase.md 5)
  double vis2 = 0.5;  // 2nd-difference (shock) coefficient; kappa2 = vis2
  double vis4 = 2.0;  // 4th-difference background coefficient; kappa4 = vis4 / 64

  bool operator==(const Dissipation&) const = default;
};

struct UpwindSettings {            // case key: numerics.upwind (roe-muscl only)
  double entropy_fix = 0.1;        // Harten's delta as a fraction of |u_n| + c
  double muscl_kappa = 1.0 / 3.0;  // kappa-scheme parameter, in [-1, 1]
  double limiter_epsilon = 1e-12;  // van Albada's constant, >= 0

  bool operator==(const UpwindSettings&) const = default;
};

struct MatrixSettings {          // case key: numerics.matrix (jst-matrix only; flux/jst_matrix.hpp)
  double acoustic_floor = 0.25;  // least acoustic eigenvalue, a fraction of the spectral radius
  double convective_floor = 0.25;  // least convective eigenvalue, the same

  bool operator==(const MatrixSettings&) const = default;
};

enum class CycleKind { kV, kW };  // case values "V", "W"

struct MultigridSettings {  // case key: numerics.multigrid
  int levels = 3;           // grid levels including the finest; 1 is single grid
  CycleKind cycle = CycleKind::kW;
  int pre_sweeps = 1;   // RK5 steps on a coarse level before going coarser
  int post_sweeps = 1;  // RK5 steps on a coarse level after its correction
  // 2nd-difference coefficient of the scalar dissipation on coarse levels (jst family)
  double coarse_vis2 = 0.1;

  bool operator==(const MultigridSettings&) const = default;
};

enum class SmootherKind { kRk5, kLuSgs };  // case values "rk5", "lu-sgs"

struct LuSgsSettings {  // case key: numerics.lu_sgs (smoother lu-sgs only; time/lu_sgs.hpp)
  double cfl = 1e6;     // pseudo-time CFL number; the default makes the step Newton-like
  double omega = 1.2;   // over-relaxation of the implicit dissipation, in [1, 4]

  bool operator==(const LuSgsSettings&) const = default;
};

struct NumericsSettings {  // case key: numerics
  SchemeKind scheme = SchemeKind::kJst;
  Dissipation dissipation;
  UpwindSettings upwind;
  MatrixSettings matrix;
  double cfl = 4.0;  // pseudo-time CFL number of the smoothed RK5 scheme, in (0, 20]
  // Implicit residual smoothing coefficient in [0, 10]; 0 switches it off. -1: derived from the
  // CFL number (eps = ((cfl / 2.3)^2 - 1) / 4, the stability bound of the smoothed scheme).
  double smoothing = 0.5;
  // Pseudo-time smoother of the multigrid: the explicit RK5 above, or implicit LU-SGS on the
  // levels where its operator suits the scheme (time/multigrid.hpp).
  SmootherKind smoother = SmootherKind::kRk5;
  LuSgsSettings lu_sgs;
  MultigridSettings multigrid;

  bool operator==(const NumericsSettings&) const = default;
};

// What a steady solution's residual drop is measured from: the first cycle's residual, of
// whatever state it starts from, or the free stream's on the same grid and attitude (an
// absolute level: a restart from a converged solution stops at once, and every point of a sweep
// converges to the same level). From the free stream the two are the same.
enum class DropFromKind { kStart, kFreeStream };  // case values "start", "free-stream"

// The stored run of the study service whose steady solution `restart` is: the service resolves
// a study's {"run": id} into steady.restart and the file's SHA-256, so that a run says what it
// started from and a file changed since is refused.
struct StoredRestart {  // case key: steady.restart_from
  int run = 0;          // the run's id, at least 1
  std::string sha256;   // of the file, 64 lower-case hex digits; "" until resolved

  bool operator==(const StoredRestart&) const = default;
};

struct SteadySettings {        // case key: steady (one steady solution)
  double phi_deg = 0.0;        // roll angle [deg], in [-90, 90]
  double delta_deg = 0.0;      // asymmetric elevon deflection [deg], in [-10, 10]
  int max_cycles = 1000;       // multigrid cycles at most
  double residual_drop = 6.0;  // stop after this many orders of density residual drop
  DropFromKind drop_from = DropFromKind::kStart;
  std::string restart;                        // HDF5 solution to start from ("" : the free stream)
  std::optional<StoredRestart> restart_from;  // what `restart` was resolved from, if stored

  bool operator==(const SteadySettings&) const = default;
};

// Where the inner cycles of a physical step start: from U^n, or from the linear extrapolation
// 2 U^n - U^(n-1) where that lowers the residual of the step's equations.
enum class InnerStartKind { kPrevious, kExtrapolated };  // case values "previous", "extrapolated"

struct TimeSettings {                // case key: time (dual time stepping)
  double dtau = 0.5;                 // physical time step in convective units (tau = t u / c_r)
  double tau_end = 400.0;            // end of the run
  int inner_max_cycles = 30;         // pseudo-time cycles per physical step at most
  double inner_residual_drop = 2.0;  // orders of inner residual drop that end a step
  double inner_cl_change = 1e-5;     // ... or this change of C_l between cycles, whichever first
  InnerStartKind inner_start = InnerStartKind::kPrevious;
  // Anderson acceleration of the inner cycles over the last this many of a step's cycles (0: none).
  int inner_anderson_depth = 0;
  // The multigrid of the inner cycles; absent: numerics.multigrid, which the steady start keeps.
  // The physical-time term damps the smooth errors the coarse levels are for, so a shallower
  // multigrid may converge a step at less cost (on `medium`, not on `paper`: docs/performance.md).
  std::optional<MultigridSettings> inner_multigrid;

  bool operator==(const TimeSettings&) const = default;
};

enum class CouplingKind { kTransferMatrix, kTrapezoidal, kBdf2, kPrescribed, kFixed };

struct MotionSettings {                                // case key: motion (testcase.md 2 and 3)
  CouplingKind coupling = CouplingKind::kTrapezoidal;  // "transfer-matrix" | "trapezoidal" |
                                                       // "bdf2" | "prescribed" | "fixed"
  double phi0_deg = 0.0;                               // initial roll angle [deg]
  double dphi0_dtau = 0.0;                             // initial roll rate [rad per unit tau]
  double inertia = 0.37340;                            // I_phi [kg m^2]
  double rho_inf = 1.21;                               // [kg / m^3]
  double s_ref = 0.46;                                 // [m^2]
  double l_ref = 1.0;                                  // [m]
  double amplitude_deg = 0.0;      // prescribed: phi = phi0 + A sin(k tau) [deg]
  double reduced_frequency = 0.0;  // prescribed: k [rad per unit tau]

  bool operator==(const MotionSettings&) const = default;
};

enum class SegmentKind { kHold, kRamp, kBump };  // case values "hold", "ramp", "bump"

struct ScheduleSegment {  // one element of schedule.segments (testcase.md 4)
  SegmentKind kind = SegmentKind::kHold;
  double tau_start = 0.0;
  double tau_end = 0.0;
  double delta_start_deg = 0.0;  // ramp: from; hold: the value held
  double delta_end_deg = 0.0;    // ramp: to
  double amplitude_deg = 0.0;    // bump: -A (1 - cos(2 pi s)) / 2 on top of delta_start_deg

  bool operator==(const ScheduleSegment&) const = default;
};

struct ScheduleSettings {        // case key: schedule
  std::string preset = "paper";  // "paper" | "none" (delta = 0) | "custom" (segments below)
  double bump_amplitude = 3.0;   // paper preset: the bump's A [deg]
  std::vector<ScheduleSegment> segments;  // custom only

  bool operator==(const ScheduleSettings&) const = default;
};

struct OutputSettings {              // case key: output
  int checkpoint_every = 50;         // physical steps between checkpoints
  int progress_every = 1;            // physical steps (or cycles) between progress lines
  std::vector<double> snapshot_tau;  // surface C_p and volume snapshots at these tau

  bool operator==(const OutputSettings&) const = default;
};

// What computes a run: the coupled CFD, the coefficient-table model without and with memory of
// vortex breakdown (testcase.md 8), or the steady sweeps that build such a table.
enum class EngineKind { kLevel3, kLevel2, kLevel2Hysteresis, kDatabase };
// case values "level3", "level2", "level2-hysteresis", "database"

// The table the memoryless level-2 model reads: the sweep upwards, downwards, or each sweep on
// the side it leaves phi = 0 towards (up for phi >= 0, down below: the branch reached from
// the symmetric flow).
enum class TableBranchKind { kOutward, kUp, kDown };  // case values "outward", "up", "down"

struct ModelSettings {                      // case key: model
  EngineKind engine = EngineKind::kLevel3;  // see EngineKind
  int database = 0;  // id of the stored database `table` came from (provenance); 0: none
  TableBranchKind table_branch = TableBranchKind::kOutward;  // level2 only
  // level2-hysteresis: the sweeps differ where |C_l up - C_l down| exceeds this
  double hysteresis_tolerance = 1e-4;
  std::optional<dynamics::AeroTable> table;  // required by level2 and level2-hysteresis

  bool operator==(const ModelSettings&) const = default;
};

struct DatabaseSettings {      // case key: database (engine "database")
  double phi_min_deg = -40.0;  // roll angles swept, from phi_min to phi_max [deg]
  double phi_max_deg = 40.0;   //
  double phi_step_deg = 5.0;   // ... in these steps; (max - min) / step must be an integer
  std::vector<double> delta_deg = {-5.0, 0.0, 5.0};  // elevon deflections, must include 0
  // Roll damping from a forced oscillation phi = A sin(k tau) about phi = 0 (time.dtau)
  double damping_amplitude_deg = 4.0;       // A [deg]
  double damping_reduced_frequency = 0.15;  // k [rad per unit tau]
  int damping_periods = 3;                  // periods run; the first is left out of the fit
  bool damping_free_decay = true;  // check C_lp against the decay of a free run from phi = A

  bool operator==(const DatabaseSettings&) const = default;
};

struct CaseSpec {
  std::string name = "case";  // free text, shown with the results
  GridSettings grid;
  FlowSettings flow;
  NumericsSettings numerics;
  SteadySettings steady;
  TimeSettings time;
  MotionSettings motion;
  ScheduleSettings schedule;
  OutputSettings output;
  ModelSettings model;
  DatabaseSettings database;

  bool operator==(const CaseSpec&) const = default;
};

// The bounds of a case beyond which a run would not fit a machine or a lifetime (validate):
inline constexpr long long kMaxPhysicalSteps = 1'000'000;  // physical time steps of a run
inline constexpr int kMaxGridDim = 1025;                   // points along each grid.dims
inline constexpr long long kMaxGridPoints = 1 << 24;       // points of the whole grid
inline constexpr double kMaxScheduleTau = 1e6;             // schedule and snapshot times

// The physical time steps of a run: tau_end / dtau, rounded (tau_end need not be a multiple).
long long physical_steps(const TimeSettings& time);

// Throws std::invalid_argument whose message starts with the JSON path of the offending field
// ("numerics.dissipation.vis4: -1 is below 0").
void validate(const CaseSpec& spec);

// The numerics of dual time's inner cycles: the case's, with time.inner_multigrid where given.
NumericsSettings inner_numerics(const CaseSpec& spec);

}  // namespace rollsim
