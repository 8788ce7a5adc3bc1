#!/usr/bin/python3
"""Restitution coefficient e <-> normal damping eta for the linear
spring-dashpot contact (doc/physics.md section 1), stdlib only.

Contact model (LIGGGHTS ``pair_style gran model hooke/stiffness ...
absolute_damping on``, /usr/include/liggghts/normal_model_hooke_stiffness.h):

    Fn = kn * deltan - gamman_abs * vn        (vn < 0 while approaching)

so ``gamman_abs`` IS the SPEC's eta_n [N s/m], used as given (with
``absolute_damping off`` LIGGGHTS would instead multiply ``gamman`` by m_eff).
The equation of the overlap x(t) is that of a damped oscillator

    m_eff x'' + eta x' + k x = 0,   omega0 = sqrt(k/m_eff),
    zeta = eta / (2 sqrt(m_eff k))   (damping ratio),

with m_eff = m/2 for two equal spheres and m_eff = m for a sphere on a wall
(a wall is a particle of infinite mass).  e is the ratio of normal speeds
after/before one contact; without gravity or fluid it is independent of the
impact speed (linear model), and a drop from h0 rebounds to h = e^2 h0.

Two conversions, one per LIGGGHTS setting of the model's ``limitForce``
option (checked in the header: ``if(limitForce && Fn<0) Fn = 0``, default
off for hooke/stiffness):

``linear`` (limitForce off) -- THE ONE THE SUITE USES
    The contact lasts until the overlap returns to zero, at t = pi/omega_d,
    so the dashpot pulls (Fn < 0) at the end of the contact.  Exactly

        e    = exp(-pi zeta / sqrt(1 - zeta^2))          (zeta < 1; e = 0 for
        zeta = -ln e / sqrt(pi^2 + ln^2 e)                zeta >= 1: no rebound)
        eta  = 2 zeta sqrt(m_eff k)

``clamped`` (limitForce on)
    Fn is clipped to >= 0, so the rebound ends where kn x + eta x' = 0
    (x'' = 0, the outward speed is extremal) and the sphere leaves with that
    speed.  Solving the oscillator gives (cf. Schwager & Poeschel 2007,
    Granular Matter 9:465)

        e = exp(-2 zeta arccos(zeta) / sqrt(1 - zeta^2))      zeta < 1
        e = exp(-2)                                           zeta = 1
        e = exp(-2 zeta arccosh(zeta) / sqrt(zeta^2 - 1))     zeta > 1

    e is larger than with ``linear`` for the same eta (0 < e < 1 for every
    eta); the inverse is found by bisection.

Why the suite uses ``linear`` with ``limitForce`` left off:

* it is the SPEC's contact law as written (f_cn + f_dn, no clipping) and the
  LIGGGHTS default, so every existing input (settlingSphere, packedBed,
  tests/plugins/scenes/material.in) already runs it;
* the SPEC's pair "eta = 0.02 or 0.35 N s/m (e about 0.9 or 0.1)" has the
  ratio 17.5; ``linear`` gives zeta(0.1)/zeta(0.9) = 17.6, ``clamped`` 36,
  which points to ``linear`` as the conversion behind the SPEC's figures;
* the drop test (tutorials/validation/dropTest) runs LIGGGHTS with
  limitForce off and recovers h/h0 = e^2 within 2 % for e = 0.1, 0.3, 0.9
  with this conversion (-0.43 %, +0.03 %, +0.02 % at dt = t_c/1000).
  ``clamped`` with limitForce on passes too (-0.80 %, -0.09 %, +0.01 %;
  ``dropTest/Allrun -limitForce``) and is kept for cases that switch the
  clipping on.  Mixing them fails: limitForce on with the ``linear`` eta
  gives e = 0.25 / 0.40 / 0.90 for e = 0.1 / 0.3 / 0.9, limitForce off with
  the ``clamped`` eta 0 (no rebound) / 0.17 / 0.90.

Time step: the formulas are exact for the continuous contact.  LIGGGHTS's
velocity Verlet evaluates the dashpot with the half-step velocity, and the
dashpot force jumps at the start (and, unclipped, the end) of a contact, so
the e actually obtained has an O(dt/t_c) error that depends on where in a
step the contact begins; it grows with the damping.  Measured worst case
over the contact phase for h/h0 (bias -0.4 % at e = 0.1 is gravity during
the contact):

    dt      e=0.1          e=0.3          e=0.9
    t_c/50  -20 .. -7 %    -3.0 %         -0.06 .. +0.8 %
    t_c/200 -5.3 .. -1.7 % -1.5 .. +0.7 % -0.2 .. +0.01 %
    t_c/1000 -1.2 .. -0.4 % -0.4 .. +0.03 % +-0.02 %

(t_c/500: e = 0.1 -2.2 .. -0.7 %), so dt = t_c/50 is good enough for
e >= 0.9 only; e = 0.1 within 2 % (1 % on e) for every contact phase needs
dt <= t_c/1000, the dropTest default (the study's dt = 1e-7 s is t_c/1600 for a wall
and t_c/1130 between spheres).  At e = 0.01 the run is stable but the drop
test itself is off by about -4 % in h (gravity acts during a contact as long
as the rebound is slow), -7.5 % at dt = t_c/1000.

Note the SPEC's eta values do not give e = 0.9 / 0.1 for its default sphere
(see ``--spec`` below): with m_eff = m (wall) eta = 0.02 -> e = 0.884 and
eta = 0.35 -> e = 0.050; with m_eff = m/2 (two spheres) 0.839 and ~1e-6
(zeta = 0.97, almost critical).  Because m_eff differs, ONE eta cannot give
the same e for particle-particle and particle-wall contacts (SPEC section 7
asks for the same restitution): convert e per pair and give the wall its own
atom type (``fix wall/gran ... primitive type 2 ...``) with its own
gamman_abs entry.

The collision time t_c = pi sqrt(m_eff/k) (SPEC section 1; undamped) is
about 1.1e-4 s particle-particle and 1.6e-4 s particle-wall for the SPEC
defaults; the damped ``linear`` contact lasts t_c / sqrt(1 - zeta^2).

Command line:
    restitution.py --e 0.9 [--d 2.8e-3 --rho 1123 --k 5000 --pair wall]
    restitution.py --eta 0.02 [--pair particle] [--model clamped]
    restitution.py --spec         (table for the SPEC defaults)
Output lines are "key value" pairs (easy to read from a shell).
"""
import argparse
import math
import sys

MODELS = ("linear", "clamped")
SUITE_MODEL = "linear"          # limitForce off (LIGGGHTS default)

D_DEFAULT = 2.8e-3      # m
RHO_DEFAULT = 1123.0    # kg/m3
K_DEFAULT = 5.0e3       # N/m


def sphere_mass(d, rho):
    return rho * math.pi * d ** 3 / 6.0


def effective_mass(m, pair="wall", m2=None):
    """m_eff of a contact: 'wall' -> m, 'particle' -> m m2/(m + m2)
    (m/2 for equal spheres)."""
    if pair == "wall":
        return m
    if pair == "particle":
        m2 = m if m2 is None else m2
        return m * m2 / (m + m2)
    raise ValueError("pair must be 'wall' or 'particle', not %r" % pair)


def collision_time(m_eff, k):
    """t_c = pi sqrt(m_eff / k) (undamped half period), SPEC section 1."""
    return math.pi * math.sqrt(m_eff / k)


def contact_duration(m_eff, k, eta, model=SUITE_MODEL):
    """Actual duration of a contact (no gravity): pi/omega_d for 'linear',
    the time at which Fn reaches 0 for 'clamped' (inf if none)."""
    z = eta / (2.0 * math.sqrt(m_eff * k))
    w0 = math.sqrt(k / m_eff)
    if model == "linear":
        return math.inf if z >= 1 else math.pi / (w0 * math.sqrt(1 - z * z))
    _check_model(model)
    if z < 1:
        return 2.0 * math.acos(z) / (w0 * math.sqrt(1 - z * z))
    if z == 1:
        return 2.0 / w0
    return 2.0 * math.acosh(z) / (w0 * math.sqrt(z * z - 1))


def _check_model(model):
    if model not in MODELS:
        raise ValueError("model must be one of %s, not %r" % (MODELS, model))


def e_from_zeta(zeta, model=SUITE_MODEL):
    _check_model(model)
    if zeta < 0:
        raise ValueError("damping ratio must be >= 0")
    if zeta == 0:
        return 1.0
    if model == "linear":
        if zeta >= 1:
            return 0.0
        return math.exp(-math.pi * zeta / math.sqrt(1 - zeta * zeta))
    if zeta < 1:
        return math.exp(-2 * zeta * math.acos(zeta) / math.sqrt(1 - zeta * zeta))
    if zeta == 1:
        return math.exp(-2.0)
    return math.exp(-2 * zeta * math.acosh(zeta) / math.sqrt(zeta * zeta - 1))


def zeta_from_e(e, model=SUITE_MODEL):
    _check_model(model)
    if not 0 <= e <= 1:
        raise ValueError("restitution must be in [0, 1]")
    if e == 1:
        return 0.0
    if model == "linear":
        if e == 0:
            return 1.0          # critical damping: no rebound
        le = math.log(e)
        return -le / math.sqrt(math.pi ** 2 + le * le)
    if e == 0:
        return math.inf
    # clamped: e(zeta) decreases monotonically from 1 to 0; bisect in
    # log(zeta) between the linear value (always smaller) and a bound
    lo = zeta_from_e(e, "linear") if e > 0 else 1e-12
    hi = max(2 * lo, 1.0)
    while e_from_zeta(hi, model) > e:
        hi *= 2
    for _ in range(200):
        mid = math.sqrt(lo * hi) if lo > 0 else 0.5 * hi
        if e_from_zeta(mid, model) > e:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


def eta_from_e(e, m_eff, k, model=SUITE_MODEL):
    """Absolute normal damping eta [N s/m] (LIGGGHTS gamman_abs) for e."""
    return 2.0 * zeta_from_e(e, model) * math.sqrt(m_eff * k)


def e_from_eta(eta, m_eff, k, model=SUITE_MODEL):
    """Restitution coefficient that the damping eta [N s/m] gives."""
    return e_from_zeta(eta / (2.0 * math.sqrt(m_eff * k)), model)


def _meff(args):
    return effective_mass(sphere_mass(args.d, args.rho), args.pair)


def _spec_table(args, out):
    m = sphere_mass(args.d, args.rho)
    out.write("# SPEC defaults d=%g m rho=%g kg/m3 k=%g N/m, m=%.6g kg\n"
              % (args.d, args.rho, args.k, m))
    for pair in ("particle", "wall"):
        me = effective_mass(m, pair)
        out.write("%s m_eff %.6g t_c %.6g\n" % (pair, me, collision_time(me, args.k)))
        for eta in (0.02, 0.35):
            out.write("%s eta %g zeta %.5f e_linear %.5g e_clamped %.5g\n"
                      % (pair, eta, eta / (2 * math.sqrt(me * args.k)),
                         e_from_eta(eta, me, args.k, "linear"),
                         e_from_eta(eta, me, args.k, "clamped")))
        for e in (0.1, 0.9):
            out.write("%s e %g eta_linear %.5g eta_clamped %.5g\n"
                      % (pair, e, eta_from_e(e, me, args.k, "linear"),
                         eta_from_e(e, me, args.k, "clamped")))


def main(argv=None):
    p = argparse.ArgumentParser(
        description="restitution e <-> absolute normal damping eta (N s/m) "
                    "for the linear spring-dashpot (LIGGGHTS hooke/stiffness, "
                    "absolute_damping on)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--e", type=float, help="restitution coefficient -> eta")
    g.add_argument("--eta", type=float, help="damping [N s/m] -> e")
    g.add_argument("--spec", action="store_true",
                   help="table for the SPEC defaults (both pairs, both models)")
    p.add_argument("--d", type=float, default=D_DEFAULT, help="diameter [m]")
    p.add_argument("--rho", type=float, default=RHO_DEFAULT, help="density [kg/m3]")
    p.add_argument("--k", type=float, default=K_DEFAULT, help="normal stiffness [N/m]")
    p.add_argument("--pair", choices=("wall", "particle"), default="wall",
                   help="sphere-wall (m_eff=m) or two equal spheres (m_eff=m/2)")
    p.add_argument("--model", choices=MODELS, default=SUITE_MODEL,
                   help="linear = limitForce off (suite default); "
                        "clamped = limitForce on")
    a = p.parse_args(argv)
    out = sys.stdout
    if a.spec:
        _spec_table(a, out)
        return 0
    me = _meff(a)
    tc = collision_time(me, a.k)
    if a.e is not None:
        if not 0 <= a.e <= 1:
            p.error("--e must be in [0, 1]")
        eta = eta_from_e(a.e, me, a.k, a.model)
        e = a.e
    else:
        if a.eta < 0:
            p.error("--eta must be >= 0")
        eta = a.eta
        e = e_from_eta(eta, me, a.k, a.model)
    out.write("model %s\npair %s\nm_eff %.9g\ne %.9g\neta %.9g\nzeta %.9g\n"
              "t_c %.9g\nt_contact %.9g\n"
              % (a.model, a.pair, me, e, eta, eta / (2 * math.sqrt(me * a.k)),
                 tc, contact_duration(me, a.k, eta, a.model)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
