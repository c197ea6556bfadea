// Structure-of-arrays storage of the spheres (STYLE.md habit 4). Owned by dem::System.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>  // cross products

#include "core/math.hpp"

namespace bd::dem {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "flat double views of Vec3 arrays need packed Vec3");

/// One contiguous array per attribute, all of length size(). SI units. Grains are never erased;
/// removed grains get active = 0. Indices change only in System::sort_grains(), which the owner
/// calls (the coupled model when built and every 1000 DEM steps; its modules that keep grain
/// indices follow the returned permutation).
struct Grains {
  std::vector<Vec3> x;      ///< centre position [m]
  std::vector<Vec3> v;      ///< velocity [m/s]
  std::vector<Vec3> w;      ///< angular velocity [rad/s]
  std::vector<Vec3> f;      ///< total force of the last force evaluation [N] (incl. gravity)
  std::vector<Vec3> t;      ///< total torque of the last force evaluation [N m]
  /// External force [N] / torque [N m] added by the caller (fluid, barrier contacts) before a
  /// step. They are included in every force evaluation and NOT cleared by step(); the caller
  /// resets them with System::clear_external().
  std::vector<Vec3> f_ext, t_ext;
  std::vector<double> r;      ///< radius [m]
  std::vector<double> m;      ///< mass [kg]
  std::vector<double> inv_m;  ///< 1/mass [1/kg]
  std::vector<double> inv_I;  ///< 1/moment of inertia (solid sphere 2/5 m r^2) [1/(kg m^2)]
  std::vector<uint8_t> mat;     ///< material index into System's material list
  std::vector<uint8_t> active;  ///< 1 while in the domain, 0 once removed at an outflow
  // Gear predictor-corrector history (unscaled time derivatives).
  std::vector<Vec3> a, x3, x4, x5;  ///< d2x/dt2 [m/s^2], d3x/dt3, d4x/dt4, d5x/dt5
  std::vector<Vec3> wd, w2, w3;     ///< dw/dt [rad/s^2], d2w/dt2, d3w/dt3

  std::size_t size() const { return x.size(); }
};

/// Moves a per-grain array along with a renumbering of the grains (System::sort_grains): entry i
/// goes to position new_of_old[i]. `scratch` is swapped in, so its storage is reused next time.
template <class T>
void renumber_array(std::vector<T>& a, const std::vector<int>& new_of_old, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) scratch[new_of_old[i]] = a[i];
  a.swap(scratch);
}

}  // namespace bd::dem
