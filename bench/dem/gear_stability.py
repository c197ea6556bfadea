#!/usr/bin/env python3
"""Linear stability of the DEM integrators as implemented in lib/dem (integrator.cpp, forces.cpp).

Model problems (linearised contacts, one step = a linear map; its spectral radius |lambda| > 1 means
exponential growth):

  normal:      m x'' = -k x - c x'           (Hertz tangent stiffness, Brilliantov damping c)
  tangential:  u = v + r w (contact-point velocity of a sphere on a wall), m v' = F, I w' = r F,
               F = -k_t s - g_t u_p, s_{n+1} = s_n + h u_p (spring elongation, as forces.cpp)

Gear: 6-value predictor-corrector for translation (c0 = 3/16 or 3/20), 4-value for rotation;
forces at the predicted state (one evaluation per step). Verlet: kick-drift-kick with the
half-step velocity in the forces. Usage: python3 gear_stability.py
"""
import math

C6 = {"3/16": (3/16, 251/360, 1.0, 11/18, 1/6, 1/60), "3/20": (3/20, 251/360, 1.0, 11/18, 1/6, 1/60)}
R4 = (3/8, 1.0, 3/4, 1/6)


def gear6(z, h, c, force):
    """z = [x, v, a, b, c, d] unscaled derivatives; force(x, v) -> acceleration."""
    x, v, a, b, cc, d = z
    h2, h3, h4, h5 = h*h/2, h**3/6, h**4/24, h**5/120
    xp = x + h*v + h2*a + h3*b + h4*cc + h5*d
    vp = v + h*a + h2*b + h3*cc + h4*d
    ap = a + h*b + h2*cc + h3*d
    bp = b + h*cc + h2*d
    cp = cc + h*d
    dp = d
    da = force(xp, vp) - ap
    return [xp + c[0]*h*h/2*da, vp + c[1]*h/2*da, ap + da, bp + 3*c[3]/h*da, cp + 12*c[4]/h**2*da,
            dp + 60*c[5]/h**3*da]


def spectral_radius(step, dim, squarings=40):
    """Spectral radius of the linear one-step map: rho = lim ||M^(2^k)||^(1/2^k), with M built
    column by column from step() and rescaled after each squaring (no overflow)."""
    cols = []
    for j in range(dim):
        e = [0.0]*dim
        e[j] = 1.0
        cols.append(step(e))
    M = [[cols[j][i] for j in range(dim)] for i in range(dim)]
    logscale, power = 0.0, 1
    for _ in range(squarings):
        M = [[sum(M[i][k]*M[k][j] for k in range(dim)) for j in range(dim)] for i in range(dim)]
        logscale *= 2
        power *= 2
        s = max(abs(t) for row in M for t in row)
        if not (s > 0 and math.isfinite(s)):
            return float("inf") if not math.isfinite(s) else 0.0
        M = [[t/s for t in row] for row in M]
        logscale += math.log(s)
    return math.exp(logscale / power)


def normal_gear(wh, zeta, c):
    w, h = wh, 1.0
    f = lambda x, v: -w*w*x - 2*zeta*w*v
    return spectral_radius(lambda z: gear6(z, h, C6[c], f), 6)


def normal_verlet(wh, zeta):
    w, h = wh, 1.0
    def step(z):
        x, v, a = z
        vh = v + h/2*a
        x = x + h*vh
        a = -w*w*x - 2*zeta*w*vh
        return [x, vh + h/2*a, a]
    return spectral_radius(step, 3)


def tangential(wh, zeta, integ, c="3/16"):
    """Sphere on a wall, m = 1, r = 1, I = 0.4: u' = 3.5 F; k_t chosen so that sqrt(3.5 k_t) = w."""
    h, r, m, I = 1.0, 1.0, 1.0, 0.4
    kt = wh*wh/3.5
    gt = 2*zeta*math.sqrt(kt*m)  # forces.cpp: gamma = 2 zeta_t sqrt(m* k_t)
    if integ == "verlet":
        def step(z):
            v, w, s, a, al = z
            vh, wh_ = v + h/2*a, w + h/2*al
            u = vh + r*wh_
            s = s + h*u
            F = -kt*s - gt*u
            a, al = F/m, r*F/I
            return [vh + h/2*a, wh_ + h/2*al, s, a, al]
        return spectral_radius(step, 5)
    cg = C6[c]
    def step(z):
        v, a, b, cc, d, w, al, b2, b3, s = z
        h2, h3, h4 = h*h/2, h**3/6, h**4/24
        vp = v + h*a + h2*b + h3*cc + h4*d
        ap = a + h*b + h2*cc + h3*d
        bp = b + h*cc + h2*d
        cp = cc + h*d
        wp = w + h*al + h2*b2 + h3*b3
        alp = al + h*b2 + h2*b3
        b2p = b2 + h*b3
        u = vp + r*wp
        s = s + h*u
        F = -kt*s - gt*u
        da, dal = F/m - ap, r*F/I - alp
        return [vp + cg[1]*h/2*da, ap + da, bp + 3*cg[3]/h*da, cp + 12*cg[4]/h**2*da, d + 60*cg[5]/h**3*da,
                wp + R4[0]*h*dal, alp + dal, b2p + 2*R4[2]/h*dal, b3 + 6*R4[3]/h**2*dal, s]
    return spectral_radius(step, 10)


def limit(fun, lo=1e-2, hi=2.5, tol=1e-6):
    """Largest w*h below hi with spectral radius <= 1 + tol (bisection on the first crossing)."""
    grid = [lo*(hi/lo)**(k/80) for k in range(81)]
    prev = lo
    for x in grid:
        if fun(x) > 1 + tol:
            a, b = prev, x
            for _ in range(30):
                mid = 0.5*(a + b)
                if fun(mid) > 1 + tol: b = mid
                else: a = mid
            return a
        prev = x
    return hi


if __name__ == "__main__":
    # Undamped (zeta = 0) Gear and Verlet are neutral (|lambda| = 1 within round-off) in the
    # normal model, so only damped rows are listed. A binary Hertz collision reaches
    # omega_max * t_c = 4.03 at the largest overlap (tangent stiffness 2 E* sqrt(R* delta_max)),
    # so the binary-collision floor of steps per contact is N_min = 4.03 / limit; a dense packing
    # has higher network frequencies (several contacts per grain) and needs more.
    print("largest stable omega*dt (spectral radius <= 1 + 1e-6); N_min = 4.03 / limit")
    print("| model | damping ratio | Gear c0=3/16 | Gear c0=3/20 | Verlet | N_min Gear | N_min Verlet |")
    print("|---|---|---|---|---|---|---|")
    for zeta in (0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.8):
        g16 = limit(lambda x: normal_gear(x, zeta, "3/16"))
        g20 = limit(lambda x: normal_gear(x, zeta, "3/20"))
        vv = limit(lambda x: normal_verlet(x, zeta))
        print(f"| normal | {zeta} | {g16:.3f} | {g20:.3f} | {vv:.3f} | {4.03/g16:.0f} | {4.03/vv:.1f} |", flush=True)
    # tangential: omega_t = sqrt(k_t / m_eff) with 1/m_eff = 1/m + r^2/I = 3.5/m (sphere on a
    # wall); with Mindlin k_t = 8 G* sqrt(R* delta) = 0.82 x the normal tangent stiffness
    # (nu = 0.3), omega_t = 1.69 omega_n, so N_min = 1.69 * 4.03 / limit.
    for zeta in (0.0, 0.041, 0.1, 0.215):
        g16 = limit(lambda x: tangential(x, zeta, "gear", "3/16"))
        g20 = limit(lambda x: tangential(x, zeta, "gear", "3/20"))
        vv = limit(lambda x: tangential(x, zeta, "verlet"))
        print(f"| tangential spring (sphere on wall) | {zeta} | {g16:.3f} | {g20:.3f} | {vv:.3f} | "
              f"{1.69*4.03/g16:.0f} | {1.69*4.03/vv:.1f} |", flush=True)
