// dem::System: the grain phase (SPEC Sec. 2 "Grains"; paper Eq. 2.5-2.7 and the Gear
// predictor-corrector of ref. [27]). Owns the SoA grains, walls, outflows, the neighbour list
// and the derived pair parameters. Programmatic API for the coupled loop:
//   add grains/walls -> initialise() (derives and logs numerics) -> add to f_ext/t_ext ->
//   step(dt) or substeps(n, dt) -> diagnostics().
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/math.hpp"
#include "dem/grains.hpp"
#include "dem/material.hpp"
#include "dem/neighbor.hpp"
#include "dem/walls.hpp"

namespace bd::dem {

enum class IntegratorKind { gear, verlet };
enum class TangentialKind { spring, viscous };

/// Numerical and model choices, SI units. Names are resolved at run time (STYLE.md habit 5).
struct Config {
  Vec3 gravity_m_s2 = Vec3(0.0, 0.0, -9.81);  ///< gravity vector [m/s^2], any direction
  /// "gear": Gear predictor-corrector, 6 values (5th order) for translation, 4 values for
  /// rotation (the paper's integrator, ref. [27]); "verlet": velocity Verlet (cross-check).
  std::string integrator = "gear";
  /// "spring": Coulomb-limited tangential spring (static friction, Cundall-Strack; Mindlin
  /// stiffness) plus dashpot; "viscous": paper Eq. 2.7 (no static friction).
  std::string tangential_model = "spring";
  /// "hertz_brilliantov": paper Eq. 2.6 (the only normal law; A = 0 gives elastic Hertz).
  std::string normal_model = "hertz_brilliantov";
  bool release_spring_on_slip = false;  ///< true: paper Sec. 3.2 release instead of truncation
  double v_ref_m_s = 1.0;    ///< reference impact speed for A from restitution [m/s]
  double v_max_m_s = 10.0;   ///< largest expected relative speed, for the Hertz time [m/s]
  double steps_per_contact = 50.0;  ///< dt_hertz = t_contact(v_max) / this [-]
  double rayleigh_fraction = 0.2;   ///< dt_rayleigh = this * Rayleigh step [-]
  double dt_s = -1.0;        ///< > 0 overrides the derived step [s]
  /// Verlet skin [m]; < 0: 0.2 * the largest radius. Rebuild when a grain moved skin/2.
  double skin_m = -1.0;
  /// Radius of the reference pair for A from restitution [m]; < 0: mean grain radius.
  double r_ref_m = -1.0;
  /// Overlap/radius that raises NumericalError (overlap blow-up) [-].
  double overlap_blowup = 0.5;
  /// Largest travel per step as a fraction of the radius (|v| dt / r) before the step is
  /// reported as a numerical error: a grain moving half its radius per step can reach the
  /// overlap blow-up limit in one step, unseen by the contact law.
  double step_travel_limit = 0.5;
  int threads = 0;  ///< OpenMP threads for the DEM loops; 0: OpenMP default
};

/// Run-time diagnostics (SPEC Sec. 2, issue 3), refreshed by every force evaluation.
struct Diagnostics {
  double t_s = 0.0;                    ///< simulated time [s]
  double kinetic_energy_J = 0.0;       ///< translational kinetic energy of active grains [J]
  double rotational_energy_J = 0.0;    ///< rotational kinetic energy [J]
  double max_overlap_over_radius = 0.0;  ///< last force evaluation: max delta / smaller radius
  double max_overlap_seen = 0.0;       ///< the same, largest since initialise()
  long n_contacts = 0;                 ///< grain-grain + grain-wall contacts (delta > 0)
  long n_in = 0;                       ///< active grains
  long n_out = 0;                      ///< grains removed at outflows
  double mass_out_kg = 0.0;            ///< their mass [kg]
  long n_neighbor_builds = 0;
};

class System {
 public:
  System(Config config, std::vector<Material> materials);

  /// Adds a sphere (centre [m], radius [m], material index, velocity [m/s], spin [rad/s]);
  /// returns its index. Only before initialise().
  int add_grain(const Vec3& x_m, double r_m, int material = 0, const Vec3& v_m_s = Vec3::Zero(),
                const Vec3& w_rad_s = Vec3::Zero());
  void add_wall(const Wall& w);
  void add_outflow(const Outflow& o);
  void add_channel(const ChannelSpec& c);
  void add_box(const BoxSpec& b);

  /// Validates inputs, derives pair parameters (A, gamma) and the time step, logs them.
  /// Called by the first step() if not called before.
  void initialise();
  /// One step of dt_s [s] (> 0; the planned dt() by default in substeps()).
  void step(double dt_s);
  /// n steps of dt_s each (sub-stepping inside a larger outer step of n*dt_s).
  void substeps(int n, double dt_s);
  /// step() in two halves, for a caller that computes the external forces while the DEM
  /// computes its own (the coupled loop's barrier sub-cycle on the other thread, docs/coupling.md
  /// "Barrier and grains concurrently"): begin_step(dt) predicts and evaluates the grain-grain
  /// and grain-wall forces and reads neither f_ext nor t_ext; finish_step() adds gravity and the
  /// external forces and completes the step, so begin_step + finish_step is step() exactly.
  /// begin_step needs one DEM thread (set_threads(1)); x, v and w change during it.
  void begin_step(double dt_s);
  void finish_step();
  /// finish_step() in parts: finish_grains() adds the external forces of grains [begin, end)
  /// and completes their step (any order of disjoint ranges, each grain once), end_step() then
  /// closes the step; finish_grains(0, n) + end_step() is finish_step().
  void finish_grains(long begin, long end);
  void end_step();
  /// Changes the number of threads of the DEM's own regions after initialise() (re-splits the
  /// grains; the motion changes only by the order of force summation).
  void set_threads(int n);
  int n_threads() const { return n_threads_; }
  /// Zeroes f_ext and t_ext of all grains.
  void clear_external();

  Grains& grains() { return g_; }
  const Grains& grains() const { return g_; }
  const std::vector<Wall>& walls() const { return walls_; }
  const std::vector<Material>& materials() const { return materials_; }
  const Config& config() const { return cfg_; }
  /// Parameters of the material pair (a, b); wall = true for grain-wall pairs.
  const PairParams& pair(int a, int b, bool wall = false) const;
  /// The planned time step and its derivation; initialises the system if needed.
  const TimeStepPlan& time_step_plan() {
    initialise();
    return plan_;
  }
  /// Planned time step [s] (derived or user override); initialises the system if needed.
  double dt() {
    initialise();
    return plan_.dt_s;
  }
  double time_s() const { return t_s_; }
  /// Diagnostics after the last step; energies are computed on call.
  Diagnostics diagnostics() const;
  std::size_t n_grains() const { return g_.size(); }
  double skin_m() const { return skin_m_; }

  /// Renumbers the grains in spatial order (cells of the neighbour-list size, x-major; removed
  /// grains last) so that each thread's index range is a compact slab of the domain and a
  /// grain's neighbours lie near it in memory. Every per-grain array, the Gear history, the
  /// contact springs (grain-grain and grain-wall) and the neighbour list are permuted with
  /// the grains, so the motion is the same up to the order of force summation. Returns
  /// new_of_old: grain i before the call is grain new_of_old[i] after it. A caller that keeps
  /// grain indices across the call must remap them; ids() keeps each grain's number of
  /// add_grain(). Initialises the system if needed. docs/dem.md, "Spatial order".
  const std::vector<int>& sort_grains();
  /// The add_grain() index of the grain now at each position (the identity until a sort).
  const std::vector<int>& ids() const { return id_; }
  /// Position of the grain that add_grain() numbered `id`.
  int index_of_id(int id) const { return index_of_id_[id]; }
  long n_sorts() const { return n_sorts_; }
  /// "i", or "i (added as k)" once a sort has renumbered grain i: for messages.
  std::string grain_name(long i) const;

  /// Evaluates forces at the current state without moving (used by the integrators; public
  /// for tests and for the coupling module's first step).
  void compute_forces(double dt_s);

 private:
  /// What the per-grain reduction loop of a force evaluation does after summing f and t.
  /// `deferred`: stop after the contact forces (one thread; finish_grains() reduces).
  enum class Finish { none, gear_correct, verlet_kick, deferred };
  void apply_outflows();
  /// Sets n_threads_ (what the runtime grants of n) and sizes the per-thread buffers.
  void use_threads(int n);
  void gear_step(double dt, bool defer = false);
  void verlet_step(double dt, bool defer = false);
  /// The per-grain reduction of a force evaluation over the thread's own grains (buffers,
  /// gravity, external forces) and the integrator's finish `fin`.
  void reduce_finish(int tid, Finish fin);
  /// The same over grains [begin, end) of thread tid's own range.
  void reduce_finish(int tid, long begin, long end, Finish fin);
  /// Inside a parallel region: displacement check (per-thread maxima already stored) and, when
  /// needed, the threads rebuild the list together. Returns false when a position is not finite.
  bool rebuild_in_region(int nthr);
  void compute_splits();
  /// After the pair list changed (built, or permuted by a sort): the splits and the constants of
  /// each listed pair.
  void list_changed();
  /// Inside a parallel region (all threads): contact forces, reduction, `fin` per grain.
  template <TangentialKind TK>
  void force_region(double dt, int tid, int nthr, Finish fin);
  void force_region_dispatch(double dt, int tid, int nthr, Finish fin);
  /// After a force evaluation: collects diagnostics, throws NumericalError on blow-up or NaN.
  void post_force_checks(double dt);

  Config cfg_;
  std::vector<Material> materials_;
  std::vector<PairParams> pairs_, wall_pairs_;
  Grains g_;
  std::vector<Wall> walls_;
  std::vector<Outflow> outflows_;
  std::vector<Vec3> wall_spring_;  // [wall * n + i]
  NeighborList nl_;
  std::vector<std::vector<Vec3>> fbuf_, tbuf_;  // per-thread accumulators
  // Per-thread results of a step, one cache line each (written by its thread every step).
  struct alignas(64) ThreadStats {
    double max_ov = 0.0;  // largest overlap / radius
    long contacts = 0;
    double disp2 = 0.0;  // largest squared displacement since the build
    long bad = -1;       // index of a non-finite position (-1: none)
    double step2 = 0.0;  // largest (|v| dt / r)^2 of this step
    long step_i = -1;    // and the grain that has it
  };
  std::vector<ThreadStats> thr_;
  std::vector<int> split_;         // balanced grain ranges, one per thread: its rows of the pair
                                   // loop and the grains it integrates and reduces (ownership)
  std::vector<int> acc_end_;       // per thread: 1 + the largest grain index its accumulator holds
                                   // ([split_[t], acc_end_[t]): own rows and their partners j > i)
  std::vector<double> row_work_;   // prefix sums of the estimated pair work per row (compute_splits)
  // Per listed pair k (list order): reduced radius R* = r_i r_j / (r_i + r_j) and reduced mass
  // m* = m_i m_j / (m_i + m_j), the same expressions the contact law used per contact (so the
  // same bits), computed when the list changes instead of twice per contact and step.
  std::vector<double> pair_rm_;    // [2k] R*, [2k + 1] m*
  // 1/m and 1/I per Cartesian component (3n, flat), 0 for removed grains: the Gear corrector
  // runs as one flat simd loop and leaves removed grains (zero derivatives) in place.
  std::vector<double> inv_m3_, inv_I3_;
  std::vector<int> id_, index_of_id_;  // add_grain() number of each position, and its inverse
  std::vector<int> new_of_old_;        // the last sort's permutation (returned by sort_grains)
  std::vector<std::pair<std::int64_t, int>> sort_key_;  // scratch of sort_grains
  std::vector<Vec3> sort_v3_;                           // scratch of sort_grains
  std::vector<double> sort_d_;
  std::vector<uint8_t> sort_u8_;
  std::vector<int> sort_i_;
  long n_sorts_ = 0;
  bool force_rebuild_ = true;
  double gear_k_[6] = {0, 0, 0, 0, 0, 0}, gear_q_[3] = {0, 0, 0}, kick_h_ = 0.0;
  TimeStepPlan plan_;
  IntegratorKind integ_ = IntegratorKind::gear;
  TangentialKind tang_ = TangentialKind::spring;
  double skin_m_ = 0.0;
  double t_s_ = 0.0;
  double last_dt_ = 0.0;
  bool initialised_ = false;
  bool gear_started_ = false;
  bool step_pending_ = false;  // begin_step() done, finish_step() due
  double pending_dt_ = 0.0;
  int n_threads_ = 1;
  Diagnostics diag_;
};

}  // namespace bd::dem
