// The barrier shell: mesh + Kirchhoff-Love subdivision elements + lumped mass + time integration
// (SPEC Sec. 2 "Barrier"; paper Eq. 2.8-2.16). State is structure-of-arrays over the real mesh
// nodes; the coupling adds grain contact forces to the external force arrays before a step.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Sparse>

#include "shell/mechanics.hpp"
#include "shell/mesh.hpp"

namespace bd::shell {

/// Equivalent shell material (paper Eq. 4.2 is applied upstream, in lib/scene). SI units.
struct MaterialConfig {
  double thickness_m = 0.01;      ///< h_s; paper: 0.01 m
  double E_Pa = 0.25e9;           ///< E_s; paper: 0.25 GPa (0.05-50 GPa studied)
  double nu = 0.3;                ///< Poisson ratio (paper silent; 0.3 steel-like default)
  double density_kg_m3 = 1000.0;  ///< shell density (net mass per area / h_s); default 10 kg/m^2 at h = 0.01 m
  double rim_stiffening = 10.0;   ///< modulus factor on rim-band elements (SPEC default 10x)
  /// Node mass scaling (a standard device of explicit structural dynamics): factor s >= 1 on the
  /// lumped nodal masses as they enter inertia only (explicit and implicit steps, the stable-step
  /// and frequency estimates, mass_kg() and so the grain-node contact). The net's weight
  /// (add_gravity_forces) and the kinetic energy reported as Energies::kinetic_J keep the
  /// physical mass. Raises the explicit stable step, and each grain-node contact's, by sqrt(s).
  /// 1: off. (docs/coupling.md, "Node mass scaling".)
  double mass_scale = 1.0;
};

/// Damping. model "none" or "rayleigh": C = alpha M + beta K.
/// damping_ratio > 0 sets alpha = 2 zeta omega_1 (omega_1: first natural frequency, estimated
/// at set-up) unless alpha_1_s is given explicitly (> 0).
struct DampingConfig {
  std::string model = "none";
  double damping_ratio = 0.0;  ///< zeta at the first mode (mass-proportional)
  double alpha_1_s = 0.0;      ///< mass-proportional coefficient (1/s)
  double beta_s = 0.0;         ///< stiffness-proportional coefficient (s)
};

/// Time integration.
/// "central_difference": explicit (Newmark beta = 0, gamma = 1/2), stable step from the largest
///   eigenvalue of M^-1 K (power iteration), dt = safety * 2/omega_max; advance() sub-steps
///   automatically.
/// "newmark": implicit average acceleration (beta = 1/4, gamma = 1/2): energy conserving for
///   linear problems, no numerical damping.
/// "generalized_alpha": implicit Chung & Hulbert (1993) generalised-alpha, second order, with
///   high-frequency spectral radius rho_inf (1 = average acceleration with mid-point forces,
///   0 = asymptotic annihilation): damps the unresolved membrane modes of a net stepped far
///   above its explicit limit.
/// "auto" (default): per advance(), explicit when it needs at most auto_max_substeps
///   sub-steps, generalized_alpha otherwise (threshold from the measured costs, docs/shell.md).
/// Implicit steps minimise the incremental potential by quasi-Newton iterations: analytic
/// tangent, sparse LDL^T with the symbolic factorisation computed once, the factor reused
/// across iterations and steps as the initial inverse Hessian of an L-BFGS update (refreshed
/// after slow steps), a line search on the potential's directional derivative, and step
/// halving when the iteration fails (up to max_halvings times).
struct IntegratorConfig {
  std::string name = "auto";
  double safety = 0.8;            ///< fraction of the explicit stability limit
  double newton_tol = 1e-6;       ///< relative residual tolerance (implicit): |r|_inf <= tol * force scale
  int newton_max_iter = 30;       ///< Newton iteration cap per step (implicit)
  double max_dt_s = 2.5e-3;       ///< largest implicit step used by advance() (s)
  double rho_inf = 0.5;           ///< generalized_alpha high-frequency spectral radius, [0, 1]
  /// Refresh tangent + factor at the start of the next step after a step that needed more
  /// than this many quasi-Newton iterations (and within a step after twice as many).
  int refresh_iterations = 6;
  int quasi_newton_pairs = 8;
  /// Iteration matrix with only the tensile part of the membrane geometric stiffness (positive
  /// definite under compression; the quasi-Newton pairs restore the missing curvature).
  bool tension_only_tangent = true;     ///< L-BFGS (s, y) pairs kept on top of the factorised tangent
  int max_halvings = 6;           ///< implicit step halvings on Newton failure before giving up
  int auto_max_substeps = 100;    ///< "auto": explicit while it needs at most this many sub-steps
  /// Re-measure the explicit stable step after this much simulated time since the last
  /// measurement (s; 0: never), since membrane tension raises omega_max as the barrier deforms
  /// (by about the membrane strain, so slowly). Counted in simulated time, not in advance()
  /// calls: the coupled loop calls advance() once per explicit sub-step (~400 per fluid step),
  /// where a count of 500 calls re-measured every 2.5 ms and cost ~40 % of the shell's time.
  double dt_update_period_s = 0.02;
  /// "auto", when it picks the implicit scheme: the step is also limited to
  /// auto_max_omega1_dt / omega_1, omega_1 the lowest frequency of the loaded shell (tension-only
  /// tangent, re-measured every dt_update_period_s of simulated time), which keeps the lowest
  /// loaded mode in the regime omega_1 dt <= 1 where generalized_alpha's period error
  /// ((omega_1 dt)^2/12) and its damping stay small (50 GPa pressure case: +2.36 % against the
  /// explicit solution with one step of 1.86 ms at omega_1 dt = 1.34; docs/shell.md). 0: off.
  double auto_max_omega1_dt = 1.0;
};

/// Counters of the implicit solver since construction (for benchmarks and logs).
struct ImplicitStats {
  long steps = 0, newton_iterations = 0, force_evaluations = 0, tangents = 0, factorisations = 0,
       halvings = 0, line_searches = 0;
  double tangent_s = 0, factor_s = 0, solve_s = 0;  ///< wall time in assembly, factorisation, solves
};

struct ShellConfig {
  MeshConfig mesh;
  MaterialConfig material;
  DampingConfig damping;
  IntegratorConfig integrator;
  int quadrature_points = 3;  ///< 1, 3 or 6 per element
};

/// Energies (J). external_work: integral of f_ext . dx since construction (trapezoidal).
/// kinetic_J: with the physical node masses (what the net itself carries); kinetic_inertial_J:
/// with the inertial (mass-scaled) masses, the term that closes the energy balance
/// external work = strain + kinetic_inertial + damping. Equal when MaterialConfig::mass_scale = 1.
struct Energies {
  double membrane_J = 0, bending_J = 0, kinetic_J = 0, rim_membrane_J = 0;
  double kinetic_inertial_J = 0;
  double external_work_J = 0, damping_dissipated_J = 0;
  double strain_J() const { return membrane_J + bending_J; }
};

/// Per-element fields at the current state (reference-area averages over quadrature points).
struct ElementFields {
  std::vector<double> n1_N_m, n2_N_m;          ///< principal membrane resultants (N/m), n1 >= n2
  std::vector<double> membrane_J_m2, bending_J_m2;  ///< energy densities per reference area
  std::vector<double> centroid_x_m, centroid_y_m, centroid_z_m;
};

class Shell {
 public:
  /// Builds mesh, reference geometry, masses, derived time step; logs the derived numbers.
  explicit Shell(const ShellConfig& config);

  const ShellConfig& config() const { return config_; }
  const Mesh& mesh() const { return mesh_; }
  int n_nodes() const { return mesh_.n_nodes(); }
  int n_elements() const { return mesh_.n_elements(); }

  // ---- state (SoA over real nodes; owned by the shell, the caller may write x/v/f_ext) ----
  std::vector<double> x_m, y_m, z_m;        ///< current control-node positions (m)
  std::vector<double> vx_m_s, vy_m_s, vz_m_s;  ///< velocities (m/s) at the current time
  /// Velocity over the last step, (x_{n+1} - x_n) / dt (m/s); zero before the first step. The
  /// velocity an explicit contact law evaluated at the current positions must use for its
  /// dashpot and its spring increments: the central-difference stability limit
  /// 2 (sqrt(1 + zeta^2) - zeta) / omega holds for a dashpot on this velocity; on vx_m_s (the
  /// end-of-step velocity, which the next step corrects by the new force) a critically damped
  /// contact becomes unstable from omega dt = 0.48 (docs/shell.md, "Contact forces in the
  /// explicit step").
  std::vector<double> vhx_m_s, vhy_m_s, vhz_m_s;
  /// External nodal forces (N), held until changed. The explicit scheme takes them as the force
  /// at the current positions x_n and applies them over [t_n - dt/2, t_n + dt/2] (leapfrog): a
  /// force written between two steps also replaces the held force in the last half kick.
  std::vector<double> fx_ext_N, fy_ext_N, fz_ext_N;
  /// Lumped nodal mass as it enters inertia (kg): the physical mass times
  /// MaterialConfig::mass_scale. The grain-node contact takes it for its stable step and its
  /// effective mass, since the node moves with this inertia.
  const std::vector<double>& mass_kg() const { return mass_; }
  /// Lumped nodal mass of the physical net (kg), rho h A_e / 3 per element corner (weight).
  const std::vector<double>& physical_mass_kg() const { return mass_phys_; }
  double mass_scale() const { return config_.material.mass_scale; }
  /// Add the net's own weight m_phys g (N) at every node to fx/fy/fz (physical mass: node mass
  /// scaling changes inertia, not the load).
  void add_gravity_forces(const Vec3& g_m_s2, double* fx, double* fy, double* fz) const;
  double time_s() const { return time_s_; }

  /// Internal forces dU/dx (N) at the current state into fx, fy, fz (size n_nodes); returns
  /// energies (membrane, bending, rim membrane). Thread-parallel over elements.
  /// Run-time choice of the element-force evaluation on meshes from 512 elements with more than
  /// one thread: -1 not chosen (or not applicable), 0 serial, 1 threaded; and the probes run.
  int force_threads_choice() const { return choice_.use; }
  int force_threads_probes() const { return choice_.probes; }
  void internal_forces(const double* x, const double* y, const double* z, double* fx, double* fy,
                       double* fz, double* U_membrane, double* U_bending, double* U_rim) const;

  /// Advance by dt_outer_s with automatic sub-stepping (explicit: n = ceil(dt/dt_stable);
  /// implicit: n = ceil(dt/max_dt_s)). Throws bd::NumericalError on NaN or runaway.
  void advance(double dt_outer_s);
  /// One step of the configured integrator with exactly dt_s.
  void step(double dt_s);
  /// Explicit stable step (s) from the measured largest eigenvalue of M^-1 K, times `safety`
  /// and reduced for stiffness-proportional damping.
  /// Measured lazily on first use (explicit integrator) and cached.
  double stable_dt_s() {
    if (dt_stable_s_ <= 0) update_stable_dt();
    return dt_stable_s_;
  }
  /// Re-measure omega_max at the current state (e.g. after large deformation): power iteration
  /// on M^-1/2 K M^-1/2 with the matrix-free product tangent_times.
  void update_stable_dt();
  /// K u at the current positions, K the exact tangent d^2U/dx^2 restricted to the free DOFs,
  /// u and K u over the free DOFs in free_dof_map order (node-major, xyz), by central
  /// differences of internal_forces along u (relative error ~1e-9; two force evaluations).
  void tangent_times(const Eigen::VectorXd& u, Eigen::VectorXd& Ku) const;
  double omega_max_rad_s() { stable_dt_s(); return omega_max_; }
  /// Power iterations used by the last omega_max measurement (warm-started from the previous
  /// eigenvector after the first).
  int omega_max_iterations() const { return omega_iterations_; }
  /// Sub-steps used by the last advance().
  int last_substeps() const { return last_substeps_; }
  /// Integrator used by the last advance() ("central_difference", "newmark" or
  /// "generalized_alpha"; "auto" resolves to one of them).
  const std::string& last_integrator() const { return last_integrator_; }
  const ImplicitStats& implicit_stats() const;

  /// Override thickness (m) and Young's modulus (Pa) of element e (the rim factor is NOT applied
  /// on top). Updates the lumped masses and invalidates the cached explicit stable step.
  void set_element_material(int e, double thickness_m, double E_Pa);
  /// Current per-element membrane stiffness E h / (1 - nu^2) (N/m) and bending stiffness (N m).
  const std::vector<ElementMaterial>& element_materials() const { return mat_; }

  Energies energies() const;
  /// Reaction forces (N) at fixed nodes: the force the supports exert on the shell,
  /// R = dU/dx - f_ext (zero at free nodes). The anchor load is -R.
  void reactions(std::vector<double>& rx, std::vector<double>& ry, std::vector<double>& rz) const;
  ElementFields element_fields() const;
  /// Point of the limit surface at node k (m), evaluated at the current control net. The nodes
  /// themselves are control points; the limit point differs by O(h^2 curvature).
  Vec3 limit_point(int k) const;
  /// Unit normals a_3 of the limit surface at every node (same orientation as the mesh normal
  /// e_n in the reference state), into arrays of length n_nodes. For the grain contact.
  void node_normals(double* nx, double* ny, double* nz) const;
  /// Largest displacement magnitude |x - X| over nodes (m).
  double max_displacement_m() const;

  /// Add the consistent nodal forces of a uniform pressure p (Pa) acting along the current
  /// surface normal a_3 (follower load if called every step) to fx/fy/fz (N).
  void add_pressure_forces(double p_Pa, double* fx, double* fy, double* fz) const;

  /// Sparse tangent stiffness d^2U/dx^2 (N/m) at positions (x, y, z), restricted to the DOFs
  /// with dof_map[3*node+k] >= 0 (that value is the row/column), size n_dof x n_dof. Assembled
  /// from element Hessians by central finite differences of the exact element gradient
  /// (relative accuracy ~1e-9). Implemented in tangent.cpp.
  /// tension_only: the membrane geometric part from the tensile part of the resultant only
  /// (positive semi-definite under compression; see element_hessian).
  Eigen::SparseMatrix<double> tangent_stiffness(const double* x, const double* y, const double* z,
                                                const std::vector<int>& dof_map, int n_dof,
                                                bool tension_only = false) const;
  /// DOF map of the free (unconstrained) DOFs: returns n_free, fills map (-1 for fixed).
  int free_dof_map(std::vector<int>& map) const;
  /// Call after writing x_m/y_m/z_m directly so that cached internal forces are recomputed.
  void positions_changed() { forces_valid_ = false; }

  /// Static equilibrium by Newton iterations on the free DOFs: dU/dx - f_ext - f_extra(x) = 0.
  /// `extra` (may be empty) adds configuration-dependent loads and their stiffness is taken
  /// into account by finite differences of the residual. Returns iterations used; throws
  /// bd::NumericalError if not converged in max_iter.
  using ExtraLoad = std::function<void(const double* x, const double* y, const double* z,
                                       double* fx, double* fy, double* fz)>;
  int solve_static(double rel_tol = 1e-10, int max_iter = 50, const ExtraLoad& extra = {});

  /// Lowest natural frequency (rad/s) of the linearised shell about the current state, by
  /// inverse iteration with the sparse tangent; optionally returns the mode (node-major xyz).
  double first_frequency_rad_s(std::vector<double>* mode = nullptr) const;
  /// omega_1 (rad/s) the "auto" implicit step rule used last (tension-only tangent, see
  /// IntegratorConfig::auto_max_omega1_dt); 0 before the first implicit auto step.
  double auto_omega1_rad_s() const { return omega1_; }

 private:
  void step_explicit(double dt);
  /// One implicit step of exactly dt (scheme from `scheme`); on Newton failure restores the
  /// state and takes two half steps (recursively, up to max_halvings).
  void step_implicit(double dt, const std::string& scheme, int depth = 0);
  bool try_implicit(double dt, const std::string& scheme);  // false: Newton failed, state restored
  void step_with(const std::string& scheme, double dt);
  struct Implicit;                   // tangent pattern, factor, scratch (implicit.cpp)
  Implicit& implicit();
  struct ImplicitDeleter { void operator()(Implicit* p) const; };
  std::unique_ptr<Implicit, ImplicitDeleter> imp_;
  std::string last_integrator_;
  void check_state(const char* where) const;

  ShellConfig config_;
  Mesh mesh_;
  QuadratureTable qt_;
  std::vector<QpRef> ref_;              // n_elements * nq
  std::vector<ElementMaterial> mat_;    // per element
  // The same reference data and materials in batches of kBatch elements (lane l of batch b is
  // element b * kBatch + l; lanes past the last element repeat it) for element_forces_batch.
  std::vector<QpRefBatch> ref_b_;       // n_batches * nq
  std::vector<MaterialBatch> mat_b_;    // n_batches
  void set_batch_lane(int e);           // copy ref_/mat_ of element e into its lane(s)
  std::vector<double> mass_;            // per node (kg), inertial: mass_scale x mass_phys_
  std::vector<double> mass_phys_;       // per node (kg), physical
  std::vector<double> inv_mass_;        // per node: 1 / mass, 0 at fixed nodes (explicit step)
  std::vector<int> free_nodes_;         // nodes whose translations are free, ascending
  std::vector<double> free_w_;          // per node: 1 free, 0 fixed (masks of the explicit step)
  std::vector<int> node_elem_, node_corner_;  // an element having node k as corner 0, 1 or 2
  // Element gather/scatter of internal_forces, set up once. gidx_[(b * kPatchSize + q) * kBatch
  // + l]: control point of patch slot q of the element in lane l of batch b (padding lanes
  // repeat the last element). The batched kernel writes its forces straight into fb_ (one
  // ForceBatch per batch); each control point c then sums its incidences fb_off_[fb_ptr_[c] ..
  // fb_ptr_[c + 1]) (offsets in doubles into fb_ of the x component; y and z follow at +kBatch
  // and +2 kBatch), in ascending element order: the same sums in the same order as a scatter in
  // element order, without the read-modify-write chains of one.
  std::vector<int> gidx_, fb_ptr_, fb_off_;
  struct alignas(64) ForceBatch { double f[kPatchSize][3][kBatch]; };
  mutable std::vector<ForceBatch> fb_;
  // Serial or threaded element forces, chosen at run time from timings (internal_forces; the
  // forces are the same either way, docs/shell.md "Two threads: chosen at run time").
  struct ThreadChoice {
    long calls = 0;          // evaluations since the current probe began
    long next_probe = 0;     // evaluations in the chosen mode before the next probe
    double last_start_s = 0.0;      // start of the previous evaluation of the probe
    double block_s = 0.0;           // time of the current probe block so far
    double best_s[2] = {0.0, 0.0};  // shortest block per mode in this probe (0: none yet)
    int use = -1;            // 0 serial, 1 threaded, -1 not chosen yet
    int probes = 0;
  };
  mutable ThreadChoice choice_;
  /// The mode of the next evaluation (true: threaded); runs the probes.
  bool threaded_forces_next() const;
  // scratch (no per-step allocation)
  mutable std::vector<double> xc_, yc_, zc_, fcx_, fcy_, fcz_;
  mutable std::vector<double> scratch_x_, scratch_y_, scratch_z_;
  mutable std::vector<double> kv_scratch_;  // tangent_times: perturbed positions and forces
  std::vector<double> fx_int_, fy_int_, fz_int_, ax_, ay_, az_;
  std::vector<double> fx_prev_, fy_prev_, fz_prev_;
  std::vector<double> fxa_, fya_, fza_;   // external force included in ax_ (explicit scheme)
  std::vector<double> xb_, yb_, zb_;      // positions before an implicit step (for vh*_m_s)
  double dt_last_explicit_ = 0;           // step of the last explicit half kick (s)
  double omega1_ = 0, t_omega1_s_ = -1;   // auto implicit step rule: omega_1 and when measured (-1: never)
  Eigen::VectorXd omega1_mode_;           // its mode (warm start of the next measurement)
  void update_omega1();
  /// Lowest eigenvalue omega^2 of M^-1 K by inverse iteration (K exact or tension-only), from
  /// *v when it has the right size; returns -1 when K cannot be factorised.
  double lowest_omega2(bool tension_only, Eigen::VectorXd& v, int max_iter, double tol) const;
  double time_s_ = 0, dt_stable_s_ = 0, omega_max_ = 0, alpha_ = 0, beta_ = 0;
  double work_ext_ = 0, work_damp_ = 0;
  int last_substeps_ = 0, last_logged_substeps_ = -1;
  double t_dt_measured_s_ = 0;      // simulated time of the last omega_max measurement
  Eigen::VectorXd omega_mode_;      // last power-iteration vector (warm start of the next one)
  int omega_iterations_ = 0;        // power iterations used by the last measurement
  bool forces_valid_ = false;
  std::vector<double> X0_, Y0_, Z0_;
  std::vector<double> nm_ax_, nm_ay_, nm_az_;  // Newmark accelerations
  bool nm_init_ = false;
};

}  // namespace bd::shell
