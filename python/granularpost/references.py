"""Independent reference solutions for the engine's validation cases.

Written apart from the C++ models on purpose: a test that re-used the
solver's own code could not catch an error in it. Equations are those of
doc/physics.md section 3 (Di Felice), Ergun (1952) and Richardson-Zaki (1954).
"""
import math

G = 9.81  # default only: the checks pass the case's own |g| (constant/g)


def di_felice_chi(re):
    """SPEC eq. (8)."""
    return 3.7 - 0.65 * math.exp(-((1.5 - math.log10(re)) ** 2) / 2)


def di_felice_force(r, eps, slip, rho, mu, pairing="B"):
    """Fluid force magnitude on one sphere, SPEC eqs. (6)-(10).

    pairing A: pure drag f_f0 eps^-chi; pairing B: f_f0 eps^-(chi+1)."""
    if slip <= 0:
        return 0.0
    re = max(2 * rho * r * eps * slip / mu, 1e-300)
    cd0 = (0.63 + 4.8 / math.sqrt(re)) ** 2
    f0 = 0.5 * cd0 * rho * math.pi * r * r * eps * eps * slip * slip
    chi = di_felice_chi(re)
    return f0 * eps ** (-chi) * (1 / eps if pairing == "B" else 1.0)


def bisect(f, a, b, tol=1e-14, itmax=400):
    fa = f(a)
    for _ in range(itmax):
        m = 0.5 * (a + b)
        fm = f(m)
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
        if b - a < tol * max(1.0, abs(b)):
            break
    return 0.5 * (a + b)


def terminal_slip(d, rho_p, rho, mu, eps=1.0, pairing="B", g=G):
    """Slip speed at which drag balances the buoyant weight."""
    r = d / 2
    vp = math.pi * d ** 3 / 6
    w = (rho_p - rho) * vp * g
    return bisect(lambda s: di_felice_force(r, eps, s, rho, mu, pairing) - w,
                  1e-12, 1e3)


def settling_history(d, rho_p, rho, mu, t_end, dt, eps=1.0, pairing="B", g=G):
    """Velocity history of a sphere released from rest in quiescent fluid,
    m dv/dt = (m - rho V) g - f(v): classical RK4."""
    r = d / 2
    vp = math.pi * d ** 3 / 6
    m = rho_p * vp
    w = (rho_p - rho) * vp * g

    def acc(v):
        return (w - di_felice_force(r, eps, v, rho, mu, pairing)) / m

    t, v = 0.0, 0.0
    out = [(t, v)]
    n = int(round(t_end / dt))
    for _ in range(n):
        k1 = acc(v)
        k2 = acc(v + 0.5 * dt * k1)
        k3 = acc(v + 0.5 * dt * k2)
        k4 = acc(v + dt * k3)
        v += dt * (k1 + 2 * k2 + 2 * k3 + k4) / 6
        t += dt
        out.append((t, v))
    return out


def ergun_dp_per_length(us, eps, d, rho, mu):
    """Ergun (1952): pressure drop per length of a fixed bed, Pa/m."""
    return (150 * mu * (1 - eps) ** 2 * us / (eps ** 3 * d * d)
            + 1.75 * rho * (1 - eps) * us * us / (eps ** 3 * d))


def homogeneous_bed_porosity(us, d, rho_p, rho, mu, pairing="B", g=G):
    """Porosity at which the fluid force on each particle of a homogeneous
    fluidized bed carries its buoyant weight (interstitial slip us/eps).

    In pairing A the weight is carried by drag plus the pressure-gradient
    force, which together equal the pairing B force; so both give the same
    porosity. With pairing A's drag alone (no pressure-gradient force) the
    balance reads f_d = buoyant weight instead: bed_porosity_drag_only."""
    r = d / 2
    vp = math.pi * d ** 3 / 6
    w = (rho_p - rho) * vp * g
    return bisect(lambda e: w - di_felice_force(r, e, us / e, rho, mu, "B"),
                  0.2, 0.999999)


def bed_porosity_drag_only(us, d, rho_p, rho, mu, g=G):
    """Porosity when particles get only the eps^(2-chi) drag (pairing A
    without its pressure-gradient force): drag alone must carry the
    buoyant weight."""
    r = d / 2
    vp = math.pi * d ** 3 / 6
    w = (rho_p - rho) * vp * g
    return bisect(lambda e: w - di_felice_force(r, e, us / e, rho, mu, "A"),
                  0.2, 0.999999)


def richardson_zaki_porosity(us, d, rho_p, rho, mu, correlation="RZ1954", g=G):
    """Richardson-Zaki: us = vt eps^n, n from the terminal Reynolds number.
    correlation: "RZ1954" (Richardson and Zaki's own piecewise n(Re_t), no
    wall: 4.65 / 4.35 Re^-0.03 / 4.45 Re^-0.1 / 2.39 below 0.2 / 1 / 500 /
    above; the validation target) or "Rowe" (1987 smooth fit of the same
    data: n = (4.7 + 0.41 Re^0.75)/(1 + 0.175 Re^0.75)). Near minimum fluidization the two
    differ by several per cent in eps (3 % for 1 mm glass in water at
    0.01 m/s), a spread of the reference itself."""
    vt = terminal_slip(d, rho_p, rho, mu, g=g)
    re = rho * vt * d / mu
    if correlation == "Rowe":
        n = (4.7 + 0.41 * re ** 0.75) / (1 + 0.175 * re ** 0.75)
    elif correlation == "RZ1954":
        if re < 0.2:
            n = 4.65
        elif re < 1:
            n = 4.35 * re ** -0.03
        elif re < 500:
            n = 4.45 * re ** -0.1
        else:
            n = 2.39
    else:
        raise ValueError(f"richardson_zaki_porosity: unknown correlation '{correlation}' "
                         "(allowed: Rowe, RZ1954)")
    return (us / vt) ** (1 / n), n, vt
