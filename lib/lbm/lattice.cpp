// Lattice set-up (voxelisation, streaming scheme, initial state), per-cell queries, the Mach
// watch and the step. The brick bookkeeping (active and fast bricks, work units, interior rows)
// is in bricks.cpp; the ghost and wall copies before a sweep in boundary.cpp; the fields the
// coupling writes (force, viscosity override, velocity targets, set state) in fields.cpp.
#include "lbm/lattice.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "core/error.hpp"
#include "core/log.hpp"

namespace bd::lbm {

using namespace d3q19;

template <class T>
Lattice<T>::Lattice(const FluidConfig& cfg, const Converter& conv)
    : free_surface_(cfg.free_surface), kappa_(cfg.conversion_tolerance) {
  const auto& g = cfg.geometry;
  const Vec3 ext = g.hi_m - g.lo_m;
  nx_ = int(std::lround(ext.x() / cfg.dx_m));
  ny_ = int(std::lround(ext.y() / cfg.dx_m));
  nz_ = int(std::lround(ext.z() / cfg.dx_m));
  if (nx_ < 1 || ny_ < 1 || nz_ < 1)
    throw InputError({{"", "fluid.geometry", log::cat(ext.transpose()), "box smaller than dx"}});
  sx_ = nx_ + 2;
  sy_ = ny_ + 2;
  sz_ = nz_ + 2;
  n_ = sx_ * sy_ * sz_;
  nbx_ = (nx_ + BX - 1) / BX;
  nby_ = (ny_ + BY - 1) / BY;
  nbz_ = (nz_ + BZ - 1) / BZ;
  for (int i = 0; i < Q; ++i) off_[i] = ex[i] + sx_ * (ey[i] + sy_ * ez[i]);
  for (int& d : dir_of_) d = -1;
  for (int i = 0; i < Q; ++i) dir_of_[(ex[i] + 1) + 3 * (ey[i] + 1) + 9 * (ez[i] + 1)] = i;
  faces_ = g.faces;
  for (int f = 0; f < 6; ++f) wall_u_lu_[f] = conv.velocity_to_lu(g.wall_velocity_m_s[f]);
  outlet_xmax_ = free_surface_ && faces_[1] == Face::open;
  normal_rec_ = free_surface_ && cfg.surface_reconstruction == "normal";

  // Collision parameters in lattice units.
  const auto& r = cfg.rheology;
  cp_.trt = cfg.collision.name == "trt";
  cp_.magic = T(cfg.collision.magic);
  cp_.kind = r.name == "bingham_capped"  ? RheoKind::bingham_capped
             : r.name == "bingham_exact" ? RheoKind::bingham_exact
                                         : RheoKind::newtonian;
  cp_.omega_base = T(1.0 / conv.tau());
  cp_.tau_pl = T(conv.tau());
  cp_.sigma_y = T(conv.stress_to_lu(r.sigma_y_Pa));
  cp_.tau_max = T(0.5 + r.cap * (conv.tau() - 0.5));
  double cs = cfg.smagorinsky_cs;
  if (cs < 0) cs = free_surface_ && conv.tau() - 0.5 < 0.01 ? 0.1 : 0.0;
  double cs_if = cfg.smagorinsky_cs_interface;
  if (cs_if < 0) cs_if = 3.0 * cs;
  if (!free_surface_) cs_if = cs;  // no interface cells
  cp_.smag = T(36.0 * cs * cs);
  cp_.smag_iface = T(36.0 * cs_if * cs_if);
  u_abort_ = cfg.u_lattice_abort;
  {
    double ul = cfg.film_u_lattice_limit;
    if (ul < 0) ul = free_surface_ ? 2.0 * cfg.u_lattice_max : 0.0;
    film_u2_ = ul * ul;
    if (ul > 0)
      log::info("lbm: film speed limit ", ul, " lattice (", conv.velocity_to_si(ul),
                " m/s) for interface cells without a liquid neighbour",
                cfg.film_u_lattice_limit < 0 ? " (auto: 2 x u_lattice_max)" : " (given)");
  }
  if (cs > 0 || cs_if > 0)
    log::info("lbm: Smagorinsky subgrid viscosity C_s = ", cs, ", interface cells ", cs_if,
              cfg.smagorinsky_cs < 0 ? log::cat(" (auto: free surface, tau - 1/2 = ", conv.tau() - 0.5,
                                                " < 0.01)")
                                     : std::string(" (given)"));
  const Vec3 g_lu = conv.acceleration_to_lu(cfg.gravity_m_s2);
  gx_ = T(g_lu.x());
  gy_ = T(g_lu.y());
  gz_ = T(g_lu.z());
  if (cp_.kind != RheoKind::newtonian)
    log::info("lbm: rheology ", r.name, ": tau_pl = ", conv.tau(), ", sigma_y = ",
              double(cp_.sigma_y), " lattice, cap ", r.cap, " x mu_pl -> tau_max = ",
              double(cp_.tau_max),
              cp_.kind == RheoKind::bingham_capped ? " (apparent viscosity capped everywhere)"
                                                   : " (plug viscosity of unyielded cells)");
  log::info("lbm: lattice ", nx_, " x ", ny_, " x ", nz_, " cells (", nbx_ * nby_ * nbz_,
            " bricks of ", BX, "x", BY, "x", BZ, "), precision ", cfg.precision,
            ", gravity ", g_lu.transpose(), " lattice, free surface ",
            free_surface_ ? "on" : "off");

  flags_.assign(n_, kGas);
  if (free_surface_) {
    mass_.assign(n_, 0.0);
    phi_.assign(n_, T(0));
    rho_if_.assign(n_, T(1));
    nbcls_.assign(n_, 0);
  }
  if (cp_.kind == RheoKind::bingham_capped) tau_state_.assign(n_, cp_.tau_max);
  int nt = omp_get_max_threads();
  th_fill_.resize(nt);
  th_empty_.resize(nt);
  th_iface_.resize(nt);
  for (int t = 0; t < nt; ++t) {
    th_fill_[t].reserve(4096);
    th_empty_[t].reserve(4096);
    th_iface_[t].reserve(1 << 16);
  }
  new_iface_.reserve(1 << 14);
  active_.reserve(std::size_t(nbx_) * nby_ * nbz_);  // both at most one entry per brick
  units_.reserve(std::size_t(nbx_) * nby_ * nbz_);
  run_at_.assign(std::size_t(nbx_) * nby_ * nbz_, 0);
  build_flags(cfg, conv);
  choose_streaming(cfg);
  build_ghost_pairs();
  init_fluid(cfg, conv);
  fill_ghost_state();
  build_wall_links();
  refresh_bricks();
  log::info("lbm: ", n_fluid_cells(), " fluid cells (", n_interface_cells(), " interface), ",
            active_.size(), " active bricks, ", bytes_per_cell(), " bytes per stored cell");
  // The box is stored densely (docs/lbm.md, "Known limitations"): say how much of it can hold
  // fluid at all (cells that are not walls).
  std::int64_t open_cells = 0;
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        open_cells += !wall_type(flags_[index(i, j, k)] & kTypeMask);
      }
  const double real = double(nx_) * ny_ * nz_;
  log::info("lbm: ", open_cells, " of the ", std::int64_t(real), " stored cells can hold fluid (",
            100.0 * double(open_cells) / real, " %), the others are walls inside the box; ",
            bytes_per_cell() * real / double(std::max<std::int64_t>(open_cells, 1)),
            " bytes per cell that can hold fluid");
}

template <class T>
void Lattice<T>::coords(std::int64_t c, int& i, int& j, int& k) const {
  i = int(c % sx_) - 1;
  j = int((c / sx_) % sy_) - 1;
  k = int(c / (sx_ * sy_)) - 1;
}

template <class T>
std::int64_t Lattice<T>::canon(std::int64_t c) const {
  int p[3];
  coords(c, p[0], p[1], p[2]);
  const int n[3] = {nx_, ny_, nz_};
  for (int a = 0; a < 3; ++a) {
    if (p[a] < 0 || p[a] >= n[a]) {
      if (faces_[2 * a] != Face::periodic) return c;  // a boundary ghost: stays itself
      p[a] = (p[a] + n[a]) % n[a];
    }
  }
  return index(p[0], p[1], p[2]);
}

template <class T>
void Lattice<T>::build_flags(const FluidConfig& cfg, const Converter& conv) {
  const auto& g = cfg.geometry;
  const std::uint8_t solid = g.solid_model == "free_slip" ? kSlip : kSolid;
  const double dx = cfg.dx_m;
  const int n[3] = {nx_, ny_, nz_};
  for (int k = -1; k <= nz_; ++k)
    for (int j = -1; j <= ny_; ++j)
      for (int i = -1; i <= nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        const int p[3] = {i, j, k};
        int face = -1;
        bool ghost = false;
        for (int a = 0; a < 3 && face < 0; ++a) {
          if (p[a] < 0 || p[a] >= n[a]) {
            ghost = true;
            const int f = 2 * a + (p[a] < 0 ? 0 : 1);
            if (faces_[f] != Face::periodic) face = f;
          }
        }
        if (face >= 0) {
          switch (faces_[face]) {
            case Face::wall:
              flags_[c] = wall_u_lu_[face].squaredNorm() > 0 ? std::uint8_t(kMoving0 + face)
                                                             : std::uint8_t(kSolid);
              break;
            case Face::free_slip: flags_[c] = kSlip; break;
            // Free surface: atmosphere beyond open faces, except the x+ outlet, which is a
            // zero-gradient outflow like open faces without free surface.
            case Face::open:
              flags_[c] = free_surface_ && face != 1 ? std::uint8_t(kGas) : std::uint8_t(kOpen);
              break;
            default: break;
          }
          continue;
        }
        if (ghost) continue;  // periodic ghost: filled from its source cell
        const Vec3 x = g.lo_m + dx * Vec3(i + 0.5, j + 0.5, k + 0.5);
        bool is_solid = false;
        if (g.channel) {
          const double R = g.channel->radius_m;
          const double dz = x.z() - R;
          if (x.z() < R && x.y() * x.y() + dz * dz > R * R) is_solid = true;
        }
        for (const auto& b : g.solid_boxes)
          if ((x.array() >= b.lo_m.array()).all() && (x.array() <= b.hi_m.array()).all())
            is_solid = true;
        flags_[c] = is_solid ? solid : std::uint8_t(free_surface_ ? kGas : kLiquid);
      }
}

template <class T>
void Lattice<T>::choose_streaming(const FluidConfig& cfg) {
  const std::string& m = cfg.streaming;
  if (m != "auto" && m != "two_array" && m != "aa")
    throw InputError({{"", "fluid.streaming", m, "one of auto, two_array, aa"}});
  // AA streaming needs every boundary rule to read only the cell's own locations or a solid
  // cell's (docs/lbm.md "In-place streaming"): the free surface's mass exchange, the open
  // face's zero gradient and the free-slip reflection read a fluid neighbour's.
  const char* why = free_surface_ ? "the free surface"
                    : std::any_of(flags_.begin(), flags_.end(),
                                  [](std::uint8_t f) { return f == kSlip || f == kOpen; })
                        ? "free-slip or open boundary cells"
                        : nullptr;
  if (m == "aa" && why)
    throw InputError({{"", "fluid.streaming", m,
                       log::cat("\"two_array\" or \"auto\": in-place streaming does not take ",
                                why)}});
  aa_ = m != "two_array" && !why;
  fa_.assign(std::size_t(Q) * n_, T(0));
  if (!aa_) fb_.assign(std::size_t(Q) * n_, T(0));
  src_ = fa_.data();
  dst_ = aa_ ? fa_.data() : fb_.data();
  log::info("lbm: streaming ", aa_ ? "in place (AA, one population array)" : "two arrays (pull)",
            aa_ || m == "two_array" ? "" : log::cat(": ", why));
}

template <class T>
void Lattice<T>::init_fluid(const FluidConfig& cfg, const Converter& conv) {
  const auto& g = cfg.geometry;
  const Vec3 g_lu(gx_, gy_, gz_);
  std::vector<Box> boxes = cfg.initial_fluid;
  if (!free_surface_ && boxes.empty()) boxes.push_back({g.lo_m, g.hi_m});
  // Top of each box along gravity: the corner with the smallest g.x.
  auto top_of = [&](const Box& b) {
    double best = 1e300;
    for (int m = 0; m < 8; ++m) {
      const Vec3 corner((m & 1) ? b.hi_m.x() : b.lo_m.x(), (m & 2) ? b.hi_m.y() : b.lo_m.y(),
                        (m & 4) ? b.hi_m.z() : b.lo_m.z());
      best = std::min(best, g_lu.dot(corner / cfg.dx_m));
    }
    return best;
  };
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        const std::uint8_t t = flags_[c];
        if (t != kGas && t != kLiquid) continue;
        const Vec3 x = g.lo_m + cfg.dx_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
        double rho = 1.0;
        bool inside = !free_surface_;
        for (const auto& b : boxes) {
          if ((x.array() >= b.lo_m.array()).all() && (x.array() <= b.hi_m.array()).all()) {
            inside = true;
            // Rest state of the lattice equation of state p = rho / 3 under the body force
            // rho g: dp/dz = rho g gives rho = exp(3 g.(x - x_top)) (lattice units). The linear
            // form 1 + 3 g.(x - x_top) is the small-g limit; it is out of balance by the factor
            // rho (up to 29 % at 20 cells depth for g = 0.005) and drives a sloshing that
            // decays over thousands of steps near tau = 1/2 (docs/lbm.md).
            if (cfg.hydrostatic_init) rho = std::exp(3.0 * (g_lu.dot(x / cfg.dx_m) - top_of(b)));
            break;
          }
        }
        if (!inside) continue;
        flags_[c] = kLiquid;
        // src holds post-collision populations. At rest, Guo's velocity (j_pre + rho g/2)/rho
        // is 0 and the collision adds rho g, so the post-collision populations carry
        // j = +rho g/2 (streaming through the pressure gradient removes rho g again). Hydrostatic
        // start only; otherwise the plain equilibrium at j = 0.
        const Vec3 u0 = cfg.hydrostatic_init ? Vec3(0.5 * g_lu) : Vec3::Zero();
        for (int q = 0; q < Q; ++q)
          src_[post(c, q)] = T(feq_shifted<double>(q, rho, u0.x(), u0.y(), u0.z()));
        if (free_surface_) {
          mass_[c] = rho;
          phi_[c] = T(1);
        }
      }
  if (!free_surface_) return;
  fill_ghost_state();
  // Liquid cells touching gas become interface cells (full, fill level 1).
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        if (flags_[c] != kLiquid) continue;
        for (int q = 1; q < Q; ++q)
          if ((flags_[c + off_[q]] & kTypeMask) == kGas) {
            flags_[c] = kInterface;
            break;
          }
      }
  fill_ghost_state();  // periodic ghosts take the new interface flags before the classes
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        if (flags_[c] == kInterface) nbcls_[c] = classify(c);
      }
  fill_ghost_state();  // and the classes
}

template <class T>
std::uint8_t Lattice<T>::classify(std::int64_t c) const {
  bool liquid_nb = false, gas_nb = false;
  for (int q = 1; q < Q; ++q) {
    const int t = flags_[c + off_[q]] & kTypeMask;
    liquid_nb |= t == kLiquid;
    gas_nb |= t == kGas;
  }
  return !liquid_nb ? 1 : !gas_nb ? 2 : 0;
}

template <class T>
double Lattice<T>::rho_of(const T* f, std::int64_t c) const {
  double s = 1.0;
  for (int q = 0; q < Q; ++q) s += double(f[post(c, q)]);
  return s;
}

template <class T>
double Lattice<T>::rho_lu(std::int64_t c) const {
  return fluidish(flags_[c]) ? rho_of(src_, c) : 0.0;
}

template <class T>
Vec3 Lattice<T>::u_lu(std::int64_t c) const {
  if (!fluidish(flags_[c])) return Vec3::Zero();
  const double rho = rho_of(src_, c);
  Vec3 j = Vec3::Zero();
  for (int q = 0; q < Q; ++q) j += double(src_[post(c, q)]) * Vec3(ex[q], ey[q], ez[q]);
  Vec3 F = rho * Vec3(gx_, gy_, gz_);
  if (!force_.empty()) F += Vec3(force_[3 * c], force_[3 * c + 1], force_[3 * c + 2]);
  F += applied_target_force_lu(c);
  // src holds the post-collision populations of the last collision: j_post = j_pre + F, and
  // Guo's velocity of that collision is u = (j_pre + F/2)/rho = (j_post - F/2)/rho.
  return (j - 0.5 * F) / rho;
}

template <class T>
double Lattice<T>::fill(std::int64_t c) const {
  const int t = flags_[c] & kTypeMask;
  if (t == kLiquid) return 1.0;
  if (t != kInterface) return 0.0;
  return std::clamp(mass_[c] / rho_of(src_, c), 0.0, 1.0);
}

template <class T>
void Lattice<T>::sample_lu(std::int64_t c, double& rho, Vec3& u, double& fill) const {
  const int t = flags_[c] & kTypeMask;
  if (t != kLiquid && t != kInterface) {
    rho = 0.0;
    u.setZero();
    fill = 0.0;
    return;
  }
  // Same arithmetic as rho_of, u_lu and fill, with the populations read once.
  double r = 1.0, jx = 0.0, jy = 0.0, jz = 0.0;
  for (int q = 0; q < Q; ++q) {
    const double v = double(src_[post(c, q)]);
    r += v;
    jx += ex[q] * v;
    jy += ey[q] * v;
    jz += ez[q] * v;
  }
  Vec3 F = r * Vec3(gx_, gy_, gz_);
  if (!force_.empty()) F += Vec3(force_[3 * c], force_[3 * c + 1], force_[3 * c + 2]);
  F += applied_target_force_lu(c);
  rho = r;
  u = (Vec3(jx, jy, jz) - 0.5 * F) / r;
  fill = t == kLiquid ? 1.0 : std::clamp(mass_[c] / r, 0.0, 1.0);
}

template <class T>
double Lattice<T>::mass_lu() const {
  // One running sum in brick order, on one thread: the fluid mass sets the barrier position
  // (debris centre of mass), so a threaded reduction with a dynamic schedule made two runs of
  // one scene on two threads place the barrier one rounding apart and the chaotic run then
  // diverge (docs/lbm.md, "Reproducible on two threads"). Called at set-up and at the output
  // cadence only.
  double s = 0.0;
  const int na = int(active_.size());
  for (int a = 0; a < na; ++a) {
    const int b = active_[a];
    const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
    for (int k = k0; k < std::min(k0 + BZ, nz_); ++k)
      for (int j = j0; j < std::min(j0 + BY, ny_); ++j)
        for (int i = i0; i < std::min(i0 + BX, nx_); ++i) {
          const std::int64_t c = index(i, j, k);
          const std::uint8_t f = flags_[c];
          if (f == kLiquid) s += rho_of(src_, c);
          else if (f == kInterface) s += mass_[c];
        }
  }
  return s + pool_;
}

template <class T>
std::int64_t Lattice<T>::n_fluid_cells() const {
  std::int64_t s = 0;
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) s += fluidish(flags_[index(i, j, k)]);
  return s;
}

template <class T>
std::int64_t Lattice<T>::n_interface_cells() const {
  std::int64_t s = 0;
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) s += flags_[index(i, j, k)] == kInterface;
  return s;
}

template <class T>
int Lattice<T>::count_gas_liquid_contacts() const {
  int bad = 0;
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        if (flags_[c] != kLiquid) continue;
        for (int q = 1; q < Q; ++q) bad += (flags_[c + off_[q]] & kTypeMask) == kGas;
      }
  return bad;
}

template <class T>
double Lattice<T>::bytes_per_cell() const {
  double b = (aa_ ? 1.0 : 2.0) * Q * sizeof(T) + 1.0;  // population copies + flags
  if (!mass_.empty()) b += sizeof(double) + 2 * sizeof(T) + 1;  // mass, fill, density, class
  if (!tau_state_.empty()) b += sizeof(T);
  if (!force_.empty()) b += 3 * sizeof(T);
  if (!tau_ovr_.empty()) b += sizeof(T);
  if (!tgt_.empty()) b += 7 * sizeof(T);
  return b;
}

template <class T>
Vec3 Lattice<T>::momentum_lu() const {
  Vec3 P = Vec3::Zero();
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::int64_t c = index(i, j, k);
        if (!fluidish(flags_[c])) continue;
        for (int q = 0; q < Q; ++q) P += double(src_[post(c, q)]) * Vec3(ex[q], ey[q], ez[q]);
      }
  return P;
}

template <class T>
void Lattice<T>::check_finite(double t_s) const {
  // One brick: false if a fluid cell's density is not finite and positive or its speed is above
  // the Mach watch; report: throw the error for the first such cell instead.
  auto scan = [&](int b, bool report) {
    const int i0 = (b % nbx_) * BX, j0 = ((b / nbx_) % nby_) * BY, k0 = (b / (nbx_ * nby_)) * BZ;
    for (int k = k0; k < std::min(k0 + BZ, nz_); ++k)
      for (int j = j0; j < std::min(j0 + BY, ny_); ++j)
        for (int i = i0; i < std::min(i0 + BX, nx_); ++i) {
          const std::int64_t c = index(i, j, k);
          if (!fluidish(flags_[c])) continue;
          const double r = rho_of(src_, c);
          const bool bad_r = !std::isfinite(r) || r <= 0.0;
          const double u = bad_r ? 0.0 : u_lu(c).norm();
          if (!bad_r && u <= u_abort_) continue;
          if (!report) return false;
          const char* kind = flags_[c] == kInterface ? "interface" : "liquid";
          if (bad_r)
            throw NumericalError("lbm", log::cat("density ", r, " at ", kind, " cell (", i, ", ",
                                                 j, ", ", k, ") at t = ", t_s, " s"));
          int n_gas = 0, n_liq = 0, n_if = 0;
          for (int q = 1; q < Q; ++q) {
            const int t = flags_[c + off_[q]] & kTypeMask;
            n_gas += t == kGas;
            n_liq += t == kLiquid;
            n_if += t == kInterface;
          }
          throw NumericalError(
              "lbm", log::cat("lattice speed |u| = ", u, " above the limit ", u_abort_,
                              " (Mach ", u / std::sqrt(cs2), ") at ", kind, " cell (", i, ", ", j,
                              ", ", k, "), density ", r, ", fill ", fill(c), ", neighbours ",
                              n_liq, " liquid / ", n_if, " interface / ", n_gas, " gas",
                              tau_state_.empty() ? std::string()
                                                 : log::cat(", tau ", double(tau_state_[c])),
                              " at t = ", t_s, " s; lower dt (larger u_max_expected) or refine"));
        }
    return true;
  };
  // Parallel scan for the first failing brick (in active order, as a serial scan would find
  // it); that brick is scanned again serially to throw its error.
  const int na = int(active_.size());
  int first_bad = na;
#pragma omp parallel for schedule(dynamic, 8) reduction(min : first_bad) if (na >= 64)
  for (int a = 0; a < na; ++a)
    if (a < first_bad && !scan(active_[a], false)) first_bad = a;
  if (first_bad < na) scan(active_[first_bad], true);
}

template <class T>
void Lattice<T>::step() {
  fill_ghost_populations(src_);
  // With two arrays the sweep fills each brick's wall links just before the brick (stream.cpp):
  // src_ is not written in the sweep and a link's wall slot is read only by the pull of its
  // cell, so the slot is written just before the read and is then in cache. In place (AA) all
  // links are filled before the sweep, as they were first written (the per-brick fill was
  // checked and measured with two arrays only).
  if (aa_) fill_wall_links();
  // Target forces are a record of the last collision: reset those of the previous one, and
  // this collision writes the cells targeted now.
  for (auto c : tgt_applied_)
    for (int a = 0; a < 3; ++a) tgt_force_[3 * c + a] = T(0);
  tgt_applied_ = tgt_cells_;
  stream_collide();
  if (free_surface_) free_surface_update();
  if (aa_)
    odd_ = !odd_;
  else
    std::swap(src_, dst_);
}

std::unique_ptr<LatticeBase> make_lattice(const FluidConfig& cfg, const Converter& conv) {
  if (cfg.precision == "double") return std::make_unique<Lattice<double>>(cfg, conv);
  return std::make_unique<Lattice<float>>(cfg, conv);
}

template class Lattice<float>;
template class Lattice<double>;

}  // namespace bd::lbm
