// Sampling of a run: time series, probes, snapshots, health checks and, at the end, the
// summary scalars of SPEC Sec. 3 (force metrics, masses, rim energy, barrier demand,
// analytic estimates, utilisation and verdict).
#pragma once
#include <vector>

#include "core/math.hpp"
#include "io/result.hpp"
#include "sim/model.hpp"

namespace bd::sim {

class Recorder {
 public:
  /// Fills the result's metadata and barrier mesh from the model.
  Recorder(Model& m, io::Result& r);
  /// Records one sample at time t: the mean grain force on the barrier over the last interval
  /// (vector, N) and its component normal to the deformed surface (N).
  void sample(double t_s, const Vec3& force_N, double normal_force_N);
  /// Throws bd::NumericalError naming the module when a watchdog trips (NaN, fluid mass loss).
  void check_health(double t_s) const;
  /// Early-stop rule of force_analysis.hpp on the recorded force and kinetic energy.
  bool settled(double window_s, double tol) const;
  /// Computes every summary scalar and the verdict.
  void finish(double t_end_s, bool settled_early, double max_overlap_barrier);

 private:
  struct FluidScan {
    double mass_up_kg = 0, mass_down_kg = 0, front_x_m = 0, com_x_num = 0;
    std::vector<double> section_depth_m, section_velocity_m_s;  // per section probe
    double kinetic_J = 0;
  };
  FluidScan scan_fluid() const;
  void snapshot(double t_s);
  // Retained means upstream of the deformed barrier: a map x_s(y, z) of the net's current
  // position over the channel section (bins of twice the node spacing, mean x of the nodes in a
  // bin; empty bins and points outside the map use the undeformed plane), refreshed per sample.
  void update_surface();
  bool upstream(const Vec3& p) const;
  long surf_bin(double y, double z) const;  // bin of the map holding (y, z); -1 outside
  double surf_y0_ = 0, surf_z0_ = 0, surf_h_ = 1;
  int surf_ny_ = 0, surf_nz_ = 0;
  std::vector<double> surf_x_;
  std::vector<int> surf_n_;

  Model& m_;
  io::Result& r_;
  std::vector<int> section_cells_i_;  // lattice i index of each section probe
  std::vector<int> probe_node_;       // barrier node of each barrier_node probe (-1: other kinds)
  double next_snapshot_ = 0, snapshot_every_ = 1.0;
  size_t next_listed_ = 0;
  double fluid_mass0_ = 0;
  double gauge_best_ = 0, gauge_v_ = 0, gauge_h_ = 0, gauge_w_ = 0;  // max of v^2 h w at the gauge
};

}  // namespace bd::sim
