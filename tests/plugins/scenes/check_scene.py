#!/usr/bin/python3
"""Runs the DEM-only validation scenes of the plugin styles through
granularDEM and asserts numeric targets. Standard library only.

usage: check_scene.py <check> --exe granularDEM --sdir scenes --work dir
Each check prints its measured numbers and exits non-zero on failure.
"""
import argparse
import math
import os
import re
import subprocess
import sys

ARGS = None
FAILS = []


def run(infile, out, **var):
    """Runs one input; returns its screen output (LIGGGHTS prints errors
    there). out is a sub-directory of the work dir for the scene's files."""
    d = os.path.join(ARGS.work, out)
    os.makedirs(d, exist_ok=True)
    cmd = [ARGS.exe, '-in', infile if os.path.isabs(infile)
           else os.path.join(ARGS.sdir, infile),
           '-log', os.path.join(d, 'log.lammps'),
           '-var', 'sdir', ARGS.sdir, '-var', 'out', d]
    for k, v in var.items():
        cmd += ['-var', k, str(v)]
    p = subprocess.run(cmd, cwd=d, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True,
                       encoding='utf-8', errors='replace')
    with open(os.path.join(d, 'screen.txt'), 'w') as f:
        f.write(p.stdout)
    return p.stdout, p.returncode, d


def must_run(infile, out, **var):
    text, rc, d = run(infile, out, **var)
    if rc != 0 or 'ERROR' in text:
        print(text[-3000:])
        raise SystemExit('scene %s (%s) failed to run' % (infile, var))
    return text, d


def check(cond, msg):
    print(('PASS ' if cond else 'FAIL ') + msg)
    if not cond:
        FAILS.append(msg)


def thermo(text):
    """Rows of the last thermo block as lists of floats, plus header."""
    lines = text.splitlines()
    blocks = []
    for i, l in enumerate(lines):
        if l.split()[:1] == ['Step']:
            hdr = l.split()
            rows = []
            for m in lines[i + 1:]:
                t = m.split()
                if len(t) != len(hdr):
                    break
                try:
                    rows.append([float(x) for x in t])
                except ValueError:
                    break
            blocks.append((hdr, rows))
    return blocks


def read_dump(path):
    """{timestep: [columns...]} of a custom dump."""
    frames = {}
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith('ITEM: TIMESTEP'):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            rows = [dict(zip(cols, map(float, lines[i + 9 + k].split())))
                    for k in range(n)]
            frames[step] = rows
            i += 9 + n
        else:
            i += 1
    return frames


MECH = {'dropped': 0, 'chipping': 1, 'fragmentation': 2}


def events(path):
    """Rows of a breakage/ghadiri event log; mech 1 chipping, 2
    fragmentation, 0 dropped."""
    out = []
    with open(path) as f:
        for l in f:
            if l.startswith('#') or not l.strip():
                continue
            t = l.split()
            out.append(dict(step=int(t[0]), time=float(t[1]),
                            onset=int(float(t[2])),
                            x=[float(v) for v in t[3:6]], vs=float(t[6]),
                            mech=MECH[t[7]], d0=float(t[8]),
                            dm=float(t[9]), ds=float(t[10]),
                            npieces=int(t[11]), drem=float(t[12]),
                            fines=float(t[13]), partner=int(t[14]),
                            protrusion=float(t[15]), tag=int(t[16]),
                            scale=float(t[17]), raw=t))
    return out


# ---------------------------------------------------------------- electrostatics
G = 9.81


def expected_force(mode, lam, a):
    m, r = a['mass'], a['radius']
    x, y, z = a['x'], a['y'], a['z']
    if mode == 'constant':
        d = [1.0, -2.0, 2.0]
        n = math.sqrt(sum(c * c for c in d))
        return [lam * m * G * c / n for c in d]
    if mode == 'twowalls':
        lo, hi, dref = -0.02, 0.02, 0.01
        d1, d2 = max(x - lo, r), max(hi - x, r)
        # toward the nearer wall: +x pull of the hi wall minus the lo wall's
        return [lam * m * G * dref * (1 / d2 - 1 / d1), 0.0, 0.0]
    R, dref = 0.02, 0.01
    rr = math.hypot(x, y)
    if rr == 0.0:
        return [0.0, 0.0, 0.0]
    fr = lam * m * G * dref * (1 / max(R - rr, r) - 1 / max(R + rr, r))
    return [fr * x / rr, fr * y / rr, 0.0]


def c_elec_modes():
    lam = 2.0
    for mode in ('constant', 'twowalls', 'cylinder'):
        _, d = must_run('elec_force.in', 'elec_' + mode, mode=mode,
                        **{'lambda': lam})
        frames = read_dump(os.path.join(d, 'force.dump'))
        worst = 0.0
        for a in frames[min(frames)]:
            e = expected_force(mode, lam, a)
            f = [a['fx'], a['fy'], a['fz']]
            scale = lam * a['mass'] * G
            err = max(abs(f[k] - e[k]) for k in range(3)) / scale
            worst = max(worst, err)
            on_axis = (mode == 'twowalls' and a['x'] == 0.0) or \
                (mode == 'cylinder' and a['x'] == 0.0 and a['y'] == 0.0)
            if on_axis:
                check(max(abs(c) for c in f) == 0.0,
                      '%s: force exactly zero on the symmetry axis/plane '
                      '(id %d, |f| = %g)' % (mode, a['id'],
                                             max(abs(c) for c in f)))
        check(worst < 1e-12, '%s: max |f - analytic| / (Lambda m g) = %.2e '
              '< 1e-12 over %d particles' % (mode, worst,
                                             len(frames[min(frames)])))
    c_elec_coulomb()


def c_elec_coulomb():
    _, d = must_run('elec_coulomb.in', 'coulomb')
    rows = read_dump(os.path.join(d, 'force.dump'))[0]
    q, rc, ke = 2e-9, 3e-3, 8.9875517923e9
    worst, fmax = 0.0, 0.0
    for a in rows:
        e = [0.0, 0.0, 0.0]
        for b in rows:
            r = dist(a, b)
            if b is a or r >= rc:
                continue
            for k, c in enumerate('xyz'):
                e[k] += ke * q * q / r ** 2 * (a[c] - b[c]) / r
        f = [a['fx'], a['fy'], a['fz']]
        fmax = max(fmax, max(abs(c) for c in e))
        worst = max(worst, max(abs(f[k] - e[k]) for k in range(3)))
    check(fmax > 0 and worst < 1e-12 * fmax,
          'Coulomb option: max |f - Q^2/(4 pi eps0 r^2) sum| = %.2e N '
          '(largest force %.4e N, pair beyond cut-off ignored)' %
          (worst, fmax))
    _, d = must_run('elec_coulomb.in', 'coulomb_off', coul=0)
    rows = read_dump(os.path.join(d, 'force.dump'))[0]
    check(all(a['fx'] == 0 and a['fy'] == 0 and a['fz'] == 0 for a in rows),
          'Coulomb option off: no force')


def final_x(text):
    m = re.search(r'FINAL_X (\S+)', text)
    return float(m.group(1))


def c_elec_lambda0():
    a, _ = must_run('incline.in', 'lam0_fix', **{'lambda': 0.0, 'efix': 1})
    b, _ = must_run('incline.in', 'lam0_nofix', **{'lambda': 0.0, 'efix': 0})
    ta, tb = thermo(a)[-1][1], thermo(b)[-1][1]
    check(ta == tb and final_x(a) == final_x(b),
          'Lambda = 0: trajectory identical to no fix (%d thermo rows, '
          'final x %.12g vs %.12g)' % (len(ta), final_x(a), final_x(b)))


def c_elec_incline():
    mu = 0.3
    for theta in (30.0, 20.0):
        th = math.radians(theta)
        lam_c = math.cos(th) * (math.tan(th) / mu - 1.0)
        res = {}
        for f in (0.99, 1.01):
            t, _ = must_run('incline.in', 'incl_%g_%g' % (theta, f),
                            theta=theta, mu=mu, **{'lambda': lam_c * f})
            res[f] = final_x(t)
        check(res[0.99] > 2e-5 and res[1.01] < 1e-5,
              'incline %g deg, mu %g: Lambda_c = %.5f; slides at 0.99 '
              'Lambda_c (x = %.3e m > 2e-5), sticks at 1.01 Lambda_c '
              '(x = %.3e m < 1e-5)' % (theta, mu, lam_c, res[0.99],
                                        res[1.01]))


# ---------------------------------------------------------------- rolling
def c_roll_plane():
    for plane in (0, 1):
        roll_plane(plane)


FLOORS = {0: 'read from fix wall/gran primitive zplane',
          1: 'given to the fix (wall plane)',
          2: 'a mesh wall of two triangles (fix mesh/surface)',
          3: 'a mesh wall hidden from the fix (mesh_walls no)'}


def roll_fit(plane, mur=5e-5, R=1.4e-3):
    """Runs roll_plane.in; returns the thermo rows, the index where rolling
    starts and the fitted rolling deceleration."""
    text, _ = must_run('roll_plane.in', 'roll_plane_%d' % plane, mur=mur,
                       plane=plane)
    print('floor %s' % FLOORS[plane])
    hdr, rows = thermo(text)[-1]
    t = [r[1] for r in rows]
    v = [r[2] for r in rows]
    w = [r[3] for r in rows]
    # rolling starts once the slip |v - w R| falls below 1 % of v (the
    # undamped tangential spring keeps a small slip oscillation that
    # averages out in the fit); fit v(t) while v > 10 % of that speed
    i0 = next(i for i in range(len(t)) if v[i] > 0 and
              abs(v[i] - w[i] * R) < 0.01 * v[i])
    vr = v[i0]
    roll = range(i0, len(t))
    fit = [i for i in roll if v[i] > 0.1 * vr]
    return rows, i0, -slope(t, v, fit), len(fit)


def slope(t, v, idx):
    """Least-squares dv/dt over the samples idx."""
    n = len(idx)
    mt = sum(t[i] for i in idx) / n
    mv = sum(v[i] for i in idx) / n
    return sum((t[i] - mt) * (v[i] - mv) for i in idx) / \
        sum((t[i] - mt) ** 2 for i in idx)


def roll_plane(plane):
    mur, R = 5e-5, 1.4e-3
    rows, i0, decel, n = roll_fit(plane, mur, R)
    t = [r[1] for r in rows]
    v = [r[2] for r in rows]
    w = [r[3] for r in rows]
    vr = v[i0]
    a_exp = 5 * mur * G / (7 * R)
    err = abs(decel - a_exp) / a_exp
    check(err < 0.01, 'rolling on a plane: deceleration %.6f m/s^2 vs '
          '5 mu_r g/(7R) = %.6f (rel. error %.2e < 1 %%, %d samples)' %
          (decel, a_exp, err, n))
    t_stop = vr / a_exp + t[i0]
    late = [i for i in range(len(t)) if t[i] > t_stop + 0.02]
    vmax = max(abs(v[i]) for i in late)
    wmax = max(abs(w[i]) for i in late)
    x = [r[4] for r in rows]
    drift = max(x[i] for i in late) - min(x[i] for i in late)
    wmin = min(w[i] for i in range(i0, len(t)))
    check(wmin > -1e-9 * w[i0], 'rolling on a plane: spin not reversed '
          'beyond round-off once rolling (min w_y = %.1e 1/s, rolling start '
          '%.1f 1/s)' % (wmin, w[i0]))
    check(len(late) > 5 and vmax < 1e-9 and wmax < 1e-6 and drift < 1e-9,
          'rolling on a plane: at rest after stopping (%d samples, '
          'max |v| = %.1e m/s, max |w| = %.1e 1/s, drift %.1e m)' %
          (len(late), vmax, wmax, drift))


def c_roll_mesh():
    """The same law and target as roll_plane on a mesh floor, which fix
    rolling/cdt sees through the shared wall module; hidden from the fix
    (mesh_walls no: what it saw before) the sphere keeps rolling."""
    roll_plane(2)
    mur, R = 5e-5, 1.4e-3
    a_exp = 5 * mur * G / (7 * R)
    _, _, decel, n = roll_fit(3, mur, R)
    check(abs(decel) < 0.02 * a_exp,
          'mesh floor hidden from the fix: no rolling resistance, '
          'deceleration %.2e m/s^2 (< 2 %% of %.6f, %d samples)' %
          (decel, a_exp, n))


def c_roll_bend():
    """Down a mesh incline (tan theta = 0.05) over a concave STL bend onto a
    mesh flat: rolling acceleration 5/7 g (sin theta - mu_r cos theta / R)
    on the incline, deceleration 5 mu_r g / (7R) on the flat; with the mesh
    hidden from the fix 5/7 g sin theta and none."""
    mur, R, tn = 5e-5, 1.4e-3, 0.05
    th = math.atan(tn)
    a_fl = 5 * mur * G / (7 * R)
    for meshfix in (1, 0):
        text, _ = must_run('roll_bend.in', 'roll_bend_%d' % meshfix, mur=mur,
                           meshfix=meshfix)
        rows = thermo(text)[-1][1]
        t = [r[1] for r in rows]
        v = [math.copysign(math.hypot(r[2], r[3]), r[2]) for r in rows]
        w = [r[4] for r in rows]
        x = [r[5] for r in rows]
        # incline: clear of the start and of the bend; flat: rolling again
        # after the small hops at the bend
        up = [i for i in range(len(t)) if -0.0115 < x[i] < -0.002]
        i1 = next(i for i in range(len(t)) if x[i] > 0.004)
        vb = v[i1]
        flat = [i for i in range(i1, len(t)) if v[i] > 0.1 * vb and
                abs(v[i] - w[i] * R) < 0.01 * v[i]]
        a_up, a_down = slope(t, v, up), -slope(t, v, flat)
        e_up = 5.0 / 7.0 * G * (math.sin(th) -
                                meshfix * mur / R * math.cos(th))
        e_down = meshfix * a_fl
        label = 'STL bend, mesh %s the fix' % ('seen by' if meshfix else
                                               'hidden from')
        check(abs(a_up - e_up) < 0.01 * e_up,
              '%s: incline acceleration %.6f m/s^2 vs 5/7 g (sin theta%s) = '
              '%.6f (%d samples, within 1 %%)' %
              (label, a_up, ' - mu_r cos theta / R' if meshfix else '',
               e_up, len(up)))
        check(abs(a_down - e_down) < 0.01 * a_fl,
              '%s: flat deceleration %.6f m/s^2 vs %.6f (%d samples, within '
              '1 %% of 5 mu_r g/(7R))' % (label, a_down, e_down, len(flat)))


def c_roll_match():
    a, _ = must_run('roll_groove.in', 'groove_builtin', builtin=1)
    ra = thermo(a)[-1][1]
    for law in ('own', 'relative'):
        b, _ = must_run('roll_groove.in', 'groove_plugin_' + law, builtin=0,
                        law=law)
        rb = thermo(b)[-1][1]
        travel = max(r[2] for r in ra) - ra[0][2]
        dx = max(abs(p[2] - q[2]) for p, q in zip(ra, rb))
        # before the first reversal of the spin (where the plugin's clamp
        # can act and LIGGGHTS' model cannot) the two must agree to
        # round-off
        first = next(i for i, r in enumerate(ra) if r[4] < 0)
        dx0 = max(abs(p[2] - q[2]) for p, q in zip(ra[:first], rb[:first]))
        check(travel > 1e-3 and dx < 0.01 * travel and dx0 < 1e-9 * travel,
              'equal spheres, law %s: fix rolling/cdt mu_r vs built-in cdt '
              'mu_r/r_eff: travel %.4e m, max |dx| %.2e m (< 1 %% of '
              'travel), until first spin reversal (t = %.3f s) %.2e m' %
              (law, travel, dx, ra[first][1], dx0))
        xa, xb = ra[-1][2], rb[-1][2]
        check(abs(xa - xb) < 0.01 * travel,
              'equal spheres, law %s: rest position %.6e vs %.6e m' %
              (law, xa, xb))


# ------------------------------------------------------------- rolling laws
# fix rolling/cdt law own | relative on spheres held in place (roll_spin.in).
ROLL_R, ROLL_RHO, ROLL_KN, ROLL_MUR, ROLL_DT = 1.4e-3, 1123.0, 5000.0, 5e-5, \
    1e-5
ROLL_DELTA = 1e-5  # overlap of every contact, m


def roll_inertia():
    m = ROLL_RHO * math.pi / 6 * (2 * ROLL_R) ** 3
    return 0.4 * m * ROLL_R ** 2


def write_spin_data(path, atoms):
    """atoms: [(x, y, z, wx, wy, wz, vx, vy, vz)]; LIGGGHTS data file of
    equal spheres (diameter 2R, density rho) with these spins."""
    with open(path, 'w') as f:
        f.write('fix rolling/cdt law check (check_scene.py)\n\n%d atoms\n'
                '1 atom types\n\n-0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n'
                '-0.01 0.01 zlo zhi\n\nAtoms\n\n' % len(atoms))
        for k, a in enumerate(atoms):
            f.write('%d 1 %.17g %.17g %.17g %.17g %.17g\n' %
                    (k + 1, 2 * ROLL_R, ROLL_RHO, a[0], a[1], a[2]))
        f.write('\nVelocities\n\n')
        for k, a in enumerate(atoms):
            v = a[6:9] if len(a) > 6 else (0.0, 0.0, 0.0)
            f.write('%d %.17g %.17g %.17g %.17g %.17g %.17g\n' %
                    ((k + 1,) + tuple(v) + tuple(a[3:6])))


def spin_run(name, atoms, law, nsteps=0):
    d = os.path.join(ARGS.work, name)
    os.makedirs(d, exist_ok=True)
    data = os.path.join(d, 'spin.data')
    write_spin_data(data, atoms)
    _, d = must_run('roll_spin.in', name, data=data, law=law, nsteps=nsteps,
                    mur=ROLL_MUR, kn=ROLL_KN)
    return read_dump(os.path.join(d, 'spin.dump'))


def roll_contacts(rows):
    """Overlaps of the touching pairs, as the fix computes them."""
    out = []
    for a in range(len(rows)):
        for b in range(a + 1, len(rows)):
            ov = 2 * ROLL_R - dist(rows[a], rows[b])
            if ov > 0:
                out.append((a, b, ov))
    return out


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def expected_torques(rows, law):
    """Closed forms of SPEC section 1 at each sphere: law own, sum over i's
    contacts of mu_r k_n delta along -w_i/|w_i| (w_i itself); law relative,
    per contact mu_r k_n delta along -(w_i - w_j)_t/|.|, t = tangential to
    the contact normal, and the opposite on j. Clamp inactive (checked)."""
    tq = [[0.0, 0.0, 0.0] for _ in rows]
    w = [[r['omegax'], r['omegay'], r['omegaz']] for r in rows]
    I = roll_inertia()
    fsum = [0.0] * len(rows)
    for a, b, ov in roll_contacts(rows):
        t = ROLL_MUR * ROLL_KN * ov
        if law == 'own':
            fsum[a] += t
            fsum[b] += t
            continue
        n = unit([rows[a][c] - rows[b][c] for c in 'xyz'])
        wr = [w[a][k] - w[b][k] for k in range(3)]
        wn = sum(wr[k] * n[k] for k in range(3))
        wt = [wr[k] - wn * n[k] for k in range(3)]
        if max(abs(c) for c in wt) == 0.0:
            continue
        assert t < 0.5 * I * math.sqrt(sum(c * c for c in wt)) / ROLL_DT
        u = unit(wt)
        for k in range(3):
            tq[a][k] -= t * u[k]
            tq[b][k] += t * u[k]
    if law == 'own':
        for a in range(len(rows)):
            if fsum[a] > 0 and max(abs(c) for c in w[a]) > 0:
                assert fsum[a] < I * math.sqrt(sum(c * c for c in w[a])) / \
                    ROLL_DT
                u = unit(w[a])
                tq[a] = [-fsum[a] * c for c in u]
    return tq


def pair_atoms(w1, w2, v=False):
    """Two touching spheres on the x axis, overlap ROLL_DELTA."""
    h = ROLL_R - ROLL_DELTA / 2
    return [(-h, 0.0, 0.0) + tuple(w1), (h, 0.0, 0.0) + tuple(w2)]


def triangle_atoms(W, rigid_v=True):
    """Three touching spheres (equilateral, overlap ROLL_DELTA) in the x-y
    plane around the origin, all spinning at (0, 0, W); rigid_v: with the
    velocities W z x r of a rigid rotation about the centre."""
    s = 2 * ROLL_R - ROLL_DELTA
    rc = s / math.sqrt(3)
    out = []
    for k in range(3):
        a = 2 * math.pi * k / 3
        x, y = rc * math.cos(a), rc * math.sin(a)
        v = (-W * y, W * x, 0.0) if rigid_v else (0.0, 0.0, 0.0)
        out.append((x, y, 0.0, 0.0, 0.0, W) + v)
    return out


def torque_check(label, frames, law, scale):
    rows = frames[0]
    exp = expected_torques(rows, law)
    got = [[r['tqx'], r['tqy'], r['tqz']] for r in rows]
    err = max(abs(got[a][k] - exp[a][k]) for a in range(len(rows))
              for k in range(3))
    check(err <= 1e-9 * scale,
          '%s, law %s: torques %s N m vs closed form %s (max |diff| %.1e '
          '<= 1e-9 mu_r k_n delta = %.1e)' %
          (label, law, fmt_vecs(got), fmt_vecs(exp), err, 1e-9 * scale))
    return got, exp


def fmt_vecs(vs):
    return '[' + ', '.join('(%.6g %.6g %.6g)' % tuple(v) for v in vs) + ']'


def c_roll_laws():
    """(a) one sphere of a touching pair spinning, the other at rest;
    (b) a pair and a triangle turning as one rigid body (w_i = w_j):
    torques after one force evaluation against the closed forms."""
    T = ROLL_MUR * ROLL_KN * ROLL_DELTA
    W = 40.0
    for tag, w1 in (('w1 tangential (0, 24, 32)', (0.0, 24.0, 32.0)),
                    ('w1 (2, 3, 6) W/7 with a part along the normal',
                     tuple(W * c / 7 for c in (2.0, 3.0, 6.0)))):
        for law in ('own', 'relative'):
            f = spin_run('laws_pair_%s_%d' % (law, w1[0] != 0),
                         pair_atoms(w1, (0.0, 0.0, 0.0)), law)
            got, _ = torque_check('spinning pair, ' + tag, f, law, T)
            m1 = math.sqrt(sum(c * c for c in got[0]))
            m2 = math.sqrt(sum(c * c for c in got[1]))
            if law == 'own':
                check(m2 == 0.0 and abs(m1 - T) <= 1e-9 * T,
                      'spinning pair, %s, law own: only the spinning sphere '
                      'braked, |T1| = %.9e (mu_r k_n delta = %.9e), |T2| = '
                      '%g' % (tag, m1, T, m2))
            else:
                opp = max(abs(got[0][k] + got[1][k]) for k in range(3))
                check(abs(m1 - T) <= 1e-9 * T and opp <= 1e-12 * T,
                      'spinning pair, %s, law relative: both braked, equal '
                      'and opposite (|T1| = %.9e, |T1 + T2| = %.1e)' %
                      (tag, m1, opp))
    wr = tuple(W * c / 7 for c in (2.0, 3.0, 6.0))
    for label, atoms, ncon in (
            ('rigid pair w_i = w_j = (2, 3, 6) W/7', pair_atoms(wr, wr), 1),
            ('rigid triangle w_i = (0, 0, W), v = w x r',
             triangle_atoms(W), 2)):
        for law in ('own', 'relative'):
            f = spin_run('laws_rigid%d_%s' % (ncon, law), atoms, law)
            got, _ = torque_check(label, f, law, T)
            mags = [math.sqrt(sum(c * c for c in g)) for g in got]
            if law == 'relative':
                check(all(m == 0.0 for m in mags),
                      '%s, law relative: no torque (max |T| = %g, exactly 0)'
                      % (label, max(mags)))
            else:
                check(all(abs(m - ncon * T) <= 1e-9 * T for m in mags),
                      '%s, law own: every sphere braked by %d x mu_r k_n '
                      'delta = %.9e against w (|T| = %s)' %
                      (label, ncon, ncon * T,
                       ', '.join('%.9e' % m for m in mags)))


def spin_series(frames, atom, axis):
    steps = sorted(frames)
    return [frames[s][atom][axis] for s in steps]


def c_roll_clamp():
    """The clamp never reverses a rotation: spheres held in place spin down
    under rolling/cdt alone for 40 steps. Law own: w_i falls by
    n_c mu_r k_n delta dt / I_i per step, then stops at 0 without
    overshoot, however many contacts; law relative: w_1 - w_2 falls by
    mu_r k_n delta dt (1/I_1 + 1/I_2) per step and stops at 0, w_1 + w_2
    kept (equal and opposite torques)."""
    I = roll_inertia()
    T = ROLL_MUR * ROLL_KN * ROLL_DELTA
    W = 50.0
    nsteps = 40
    cases = [
        ('pair, sphere 1 spinning', 'own', pair_atoms((0, 0, W), (0, 0, 0)),
         1),
        ('triangle, all spinning', 'own', triangle_atoms(W, False), 2),
        ('pair, sphere 1 spinning', 'relative',
         pair_atoms((0, 0, W), (0, 0, 0)), 1),
        ('triangle, all spinning', 'relative', triangle_atoms(W, False), 0),
    ]
    for label, law, atoms, ncon in cases:
        f = spin_run('clamp_%s_%d' % (law, len(atoms)), atoms, law, nsteps)
        w = [spin_series(f, a, 'omegaz') for a in range(len(atoms))]
        if law == 'own':
            rate = [w[a] for a in range(len(atoms)) if atoms[a][5] != 0]
            dw = ncon * T * ROLL_DT / I
            others = [w[a] for a in range(len(atoms)) if atoms[a][5] == 0]
        else:
            rate = [[p - q for p, q in zip(w[0], w[1])]] if ncon else w
            dw = ncon * T * ROLL_DT * 2 / I
            others = []
        # steps in which the clamp cannot act: w - (n + 1) dw > 0
        free = [n for n in range(nsteps + 1) if W - (n + 1) * dw > 0]
        dev = max(abs(r[n] - (W - n * dw)) for r in rate for n in free)
        low = min(min(r) for r in rate)
        late = max(abs(v) for r in rate for v in r[-10:])
        if ncon == 0:
            check(all(v == W for r in rate for v in r),
                  '%s, law relative (w_i = w_j): every w stays %g exactly '
                  'over %d steps' % (label, W, nsteps))
            continue
        check(dev <= 1e-9 * W and len(free) >= 5,
              '%s, law %s: constant spin-down %.6f 1/s per step over %d '
              'steps (max |w - (w0 - n dw)| = %.1e <= 1e-9 w0)' %
              (label, law, dw, len(free), dev))
        check(low >= -1e-12 * W and late <= 1e-12 * W,
              '%s, law %s: never reversed (min %.2e >= -1e-12 w0), at rest '
              'after stopping (last 10 steps max |w| %.1e <= 1e-12 w0)' %
              (label, law, low, late))
        if others:
            check(all(v == 0.0 for r in others for v in r),
                  '%s, law own: the sphere at rest gets no torque and stays '
                  'at w = 0 exactly' % label)
        if law == 'relative':
            s = [p + q for p, q in zip(w[0], w[1])]
            drift = max(abs(v - W) for v in s)
            check(drift <= 1e-12 * W,
                  '%s, law relative: w_1 + w_2 = w0 kept (max drift %.1e)'
                  % (label, drift))


def write_tube_stl(path, R=0.025, H=0.045, n=48):
    with open(path, 'w') as f:
        f.write('solid tube\n')
        for k in range(n):
            a0, a1 = 2 * math.pi * k / n, 2 * math.pi * (k + 1) / n
            p = [(R * math.cos(a0), R * math.sin(a0), 2e-4),
                 (R * math.cos(a1), R * math.sin(a1), 2e-4),
                 (R * math.cos(a1), R * math.sin(a1), H),
                 (R * math.cos(a0), R * math.sin(a0), H)]
            am = 0.5 * (a0 + a1)
            for tri in ((p[0], p[1], p[2]), (p[0], p[2], p[3])):
                f.write(' facet normal %g %g 0\n  outer loop\n' %
                        (-math.cos(am), -math.sin(am)))
                for v in tri:
                    f.write('   vertex %.9g %.9g %.9g\n' % v)
                f.write('  endloop\n endfacet\n')
        f.write('endsolid tube\n')


def heap_angle(rows, d=2.8e-3):
    """Angle of repose: surface height h(r) = top of the highest sphere in
    radial bins of width d; least-squares line through the bins whose h lies
    between 20 % and 80 % of the peak; 0 for a single layer."""
    bins = {}
    for a in rows:
        k = int(math.hypot(a['x'], a['y']) / d)
        bins[k] = max(bins.get(k, 0.0), a['z'] + a['radius'])
    hmax = max(bins.values())
    pts = [((k + 0.5) * d, h) for k, h in bins.items()
           if 0.2 * hmax <= h <= 0.8 * hmax]
    if hmax < 1.5 * d or len(pts) < 3:
        return 0.0, hmax
    n = len(pts)
    mr = sum(p[0] for p in pts) / n
    mh = sum(p[1] for p in pts) / n
    sl = sum((p[0] - mr) * (p[1] - mh) for p in pts) / \
        sum((p[0] - mr) ** 2 for p in pts)
    return math.degrees(math.atan(-sl)), hmax


def c_roll_heap():
    """Run with law relative: under law own (the default) at mu_r = 2e-4 m
    the 1110 spheres stand as an unconfined column after the tube is
    lifted (flat top, no slope for heap_angle to fit), so this measure of
    the angle of repose holds for the relative law only."""
    stl = os.path.join(ARGS.work, 'tube.stl')
    write_tube_stl(stl)
    murs = ('0', '5e-5', '2e-4')
    procs = []
    for m in murs:
        d = os.path.join(ARGS.work, 'heap_' + m)
        os.makedirs(d, exist_ok=True)
        # an STL mesh with -screen none crashes LIGGGHTS: keep the screen
        # and send it to a file
        cmd = [ARGS.exe, '-in', os.path.join(ARGS.sdir, 'roll_heap.in'),
               '-log', os.path.join(d, 'log.lammps'), '-var', 'sdir',
               ARGS.sdir, '-var', 'out', d, '-var', 'stl', stl,
               '-var', 'mur', m, '-var', 'law', 'relative']
        procs.append((m, d, subprocess.Popen(
            cmd, cwd=d, stdout=open(os.path.join(d, 'screen.txt'), 'w'),
            stderr=subprocess.STDOUT)))
    ang = {}
    for m, d, p in procs:
        p.wait()
        text = open(os.path.join(d, 'screen.txt'), errors='replace').read()
        if p.returncode != 0 or 'ERROR' in text:
            raise SystemExit('heap run mu_r = %s failed' % m)
        f = read_dump(os.path.join(d, 'heap.dump'))
        rows = f[max(f)]
        a, h = heap_angle(rows)
        ang[m] = a
        print('heap mu_r = %s m: %d spheres left in the box, peak %.2f mm, '
              'angle of repose %.1f deg' % (m, len(rows), h * 1e3, a))
    check(ang['0'] < ang['5e-5'] < ang['2e-4'] and
          ang['2e-4'] - ang['5e-5'] > 5.0,
          'heap: angle of repose grows with mu_r (%.1f < %.1f < %.1f deg for '
          'mu_r = 0, 5e-5, 2e-4 m)' % (ang['0'], ang['5e-5'], ang['2e-4']))


# ---------------------------------------------------------------- breakage
RHO, D0 = 1123.0, 2.8e-3


def c_break_single():
    for v in (3, 8, 15):
        break_single(v)


def c_break_mesh():
    """break_single's impacts on a mesh floor (two triangles, shared edge
    under the particle): the same events and sizes; a floor moving up at
    2 m/s turns a 3 m/s fall (no event on a fixed floor) into a 5 m/s
    impact, since v_s is relative to the wall."""
    for v in (8, 15):
        break_single(v, mesh=1)
    break_single(3, mesh=1, u=2)


def break_single(v, mesh=0, u=0):
    """One particle falling at v onto the floor (a mesh wall moving up at u
    when mesh=1): below v_chip nothing, then eq. 13 or eq. 14 at v + u."""
    vi = v + u
    label = 'impact at %g m/s' % vi + (' on a mesh floor' if mesh else '') + \
        (' (fall %g m/s, floor up %g m/s)' % (v, u) if u else '')
    name = 'single_%d' % v + ('_mesh%g' % u if mesh else '')
    text, d = must_run('break_single.in', name, v=v, mesh=mesh, u=u)
    ev = events(os.path.join(d, 'events.txt'))
    frames = read_dump(os.path.join(d, 'single.dump'))
    last = frames[max(frames)]
    if vi < 4:
        check(len(ev) == 0 and len(last) == 1 and
              abs(last[0]['radius'] - D0 / 2) == 0.0,
              '%s: no event, one particle of unchanged size (%d events, '
              '%d particles)' % (label, len(ev), len(last)))
        return
    ok = len(ev) == 1
    check(ok, '%s: exactly one event (%d)' % (label, len(ev)))
    if not ok:
        return
    e = ev[0]
    check(abs(e['vs'] - vi) / vi < 5e-3,
          '%s: logged v_s = %.6f within 0.5 %% of the impact speed (contact '
          'force acts over the onset step)' % (label, e['vs']))
    vs = e['vs']
    sizes = sorted(2 * a['radius'] for a in last)
    m_before = RHO * math.pi / 6 * D0 ** 3
    m_after = sum(a['mass'] for a in last)
    if vi < 13:
        ds = (2e-4 * RHO * vs ** 2 * D0 ** 4) ** (1 / 3)
        dm = (D0 ** 3 - ds ** 3) ** (1 / 3)
        check(e['mech'] == 1 and len(last) == 2 and
              abs(sizes[0] - ds) / ds < 1e-9 and
              abs(sizes[1] - dm) / dm < 1e-9,
              '%s: one chip, d_s = %.6e m (eq. 13: %.6e), mother %.6e m '
              '(predicted %.6e)' % (label, sizes[0], ds, sizes[1], dm))
    else:
        ds = D0 * math.sqrt(2e-4 * RHO * vs ** 2 * D0)
        n = int(math.floor((D0 / ds) ** 3))
        drem = (D0 ** 3 - n * ds ** 3) ** (1 / 3)
        nfrag = sum(1 for s in sizes if abs(s - ds) / ds < 1e-9)
        nrem = sum(1 for s in sizes if abs(s - drem) / drem < 1e-7)
        check(e['mech'] == 2 and nfrag == n and nrem == 1 and
              len(last) == n + 1,
              '%s: fragmentation into %d fragments of d_s = %.6e m (eq. 14: '
              '%.6e) + remainder %.6e m' % (label, nfrag, sizes[-1], ds, drem))
    check(abs(m_after - m_before) / m_before < 1e-14,
          '%s: mass conserved, rel. error %.1e' %
          (label, abs(m_after - m_before) / m_before))
    # the check measures overlap with a floor at z = 0: the moving floor
    # has risen by then
    if not u:
        overlap_check(frames, ev, label)


def overlaps(rows, i):
    """Largest overlap of atom rows[i] with any other atom and the floor."""
    a = rows[i]
    best = max(0.0, a['radius'] - a['z'])
    for j, b in enumerate(rows):
        if j == i:
            continue
        dd = math.sqrt((a['x'] - b['x']) ** 2 + (a['y'] - b['y']) ** 2 +
                       (a['z'] - b['z']) ** 2)
        best = max(best, a['radius'] + b['radius'] - dd)
    return best


def dist(a, b):
    return math.sqrt((a['x'] - b['x']) ** 2 + (a['y'] - b['y']) ** 2 +
                     (a['z'] - b['z']) ** 2)


def overlap_check(frames, ev, label, overlap_max=0.01):
    """Bound stated by fix breakage/ghadiri: at insertion no piece overlaps
    anything (other particles, the floor, the other pieces) by more than
    overlap_max times the smaller diameter of the pair. Positions do not
    change between the insertion (pre_exchange) and the dump at the end of
    that step, so the dump shows the inserted state exactly."""
    worst = -1.0
    nchecked = 0
    bysteps = {}
    for e in ev:
        if e['mech'] > 0:
            bysteps.setdefault(e['step'], []).append(e)
    for s, evs in bysteps.items():
        if s not in frames or s - 1 not in frames:
            continue
        before = set(int(a['id']) for a in frames[s - 1])
        after = frames[s]
        pieces = [k for k, a in enumerate(after)
                  if int(a['id']) not in before or
                  int(a['id']) in set(e['tag'] for e in evs)]
        for p in pieces:
            a = after[p]
            worst = max(worst, (a['radius'] - a['z']) / (2 * a['radius']))
            for q in range(len(after)):
                if q == p:
                    continue
                b = after[q]
                ov = a['radius'] + b['radius'] - dist(a, b)
                worst = max(worst, ov / (2 * min(a['radius'], b['radius'])))
        nchecked += len(evs)
    nev = sum(1 for e in ev if e['mech'] > 0)
    check(nchecked == nev and nev > 0 and worst <= overlap_max * (1 + 1e-9),
          '%s: %d events checked; max overlap at insertion / smaller '
          'diameter = %.4f (bound %.3g)' % (label, nchecked, worst,
                                            overlap_max))


def last_thermo_row(text):
    hdr, rows = thermo(text)[-1]
    return dict(zip(hdr, rows[-1])), dict(zip(hdr, rows[0]))


def c_break_mass():
    text, d = must_run('break_many.in', 'many')
    last, first = last_thermo_row(text)
    m0 = first['mtot']
    m1 = last['mtot']
    fines = last['brk[4]']
    rel = abs(m0 - (m1 + fines)) / m0
    ev = events(os.path.join(d, 'events.txt'))
    chips = sum(1 for e in ev if e['mech'] == 1)
    frags = sum(1 for e in ev if e['mech'] == 2)
    check(first['Atoms'] == 1000 and chips > 50 and frags > 50 and
          fines > 0 and rel < 1e-12,
          '1000 particles: %d -> %d particles, %d chipping + %d '
          'fragmentation events, fines %.4e kg; |m_before - (m_after + '
          'fines)| / m_before = %.2e < 1e-12' % (first['Atoms'],
                                                 last['Atoms'], chips, frags,
                                                 fines, rel))
    check(chips == last['brk[1]'] and frags == last['brk[2]'] and
          abs(sum(e['fines'] for e in ev) - fines) <= 1e-12 * m0,
          '1000 particles: event log agrees with thermo counts (%d, %d) and '
          'fines' % (last['brk[1]'], last['brk[2]']))


def c_break_overlap():
    text, d = must_run('break_cluster.in', 'cluster')
    frames = read_dump(os.path.join(d, 'cluster.dump'))
    ev = events(os.path.join(d, 'events.txt'))
    check(len(ev) >= 5, 'cluster: %d events' % len(ev))
    overlap_check(frames, ev, 'cluster of 16 close particles')


def c_break_restart():
    for plane in (0, 1):
        break_restart(plane)


def break_restart(plane):
    """plane 1: planar layout, pieces still growing at the restart."""
    sfx = '_plane' if plane else ''
    t0, d0 = must_run('break_restart.in', 'restart_full' + sfx, phase=0,
                      plane=plane)
    t1, d1 = must_run('break_restart.in', 'restart_split' + sfx, phase=1,
                      plane=plane)
    t2, d1 = must_run('break_restart.in', 'restart_split' + sfx, phase=2,
                      plane=plane)
    if plane:
        hdr, rows = thermo(t1)[0]
        growing = dict(zip(hdr, rows[-1]))['brk[14]']
        check(growing > 0, 'restart, planar: %d pieces growing when the '
              'restart file is written' % growing)
    e0 = events(os.path.join(d0, 'events.txt'))
    e1 = events(os.path.join(d1, 'events.txt'))
    same = len(e0) == len(e1) and len(e0) == 3
    worst = 0.0
    if same:
        for a, b in zip(e0, e1):
            same = same and a['step'] == b['step'] and a['mech'] == b['mech'] \
                and a['npieces'] == b['npieces'] and a['onset'] == b['onset']
            for k in ('time', 'vs', 'd0', 'dm', 'ds', 'drem'):
                worst = max(worst, abs(a[k] - b[k]) / max(abs(a[k]), 1e-30))
    check(same and worst < 1e-9,
          'restart' + sfx + ': event log of the split run equals the continuous run '
          '(%d vs %d events, max rel. diff %.1e; the events the first '
          'part logged after its restart point were dropped)' %
          (len(e0), len(e1), worst))
    l0, _ = last_thermo_row(t0)
    l2, _ = last_thermo_row(t2)
    check(all(l0[k] == l2[k] for k in ('Atoms', 'brk[1]', 'brk[2]',
                                        'brk[3]')) and
          abs(l0['mtot'] - l2['mtot']) <= 1e-14 * l0['mtot'],
          'restart' + sfx + ': final counts equal (%d atoms, %d chips, %d frags, %d '
          'pieces) and mass equal' % (l2['Atoms'], l2['brk[1]'],
                                      l2['brk[2]'], l2['brk[3]']))
    s0 = sorted(a['radius'] for a in read_dump(
        os.path.join(d0, 'final.dump'))[max(read_dump(os.path.join(
            d0, 'final.dump')))])
    s1 = sorted(a['radius'] for a in read_dump(
        os.path.join(d1, 'final.dump'))[max(read_dump(os.path.join(
            d1, 'final.dump')))])
    check(len(s0) == len(s1) and all(abs(a - b) <= 1e-12 * a
                                     for a, b in zip(s0, s1)),
          'restart' + sfx + ': final size lists equal (%d particles)' %
          len(s1))


# ------------------------------------------------------- breakage in a slab
SLAB_Z0 = 1.4e-3


def rows_of(text):
    hdr, rows = thermo(text)[-1]
    return [dict(zip(hdr, r)) for r in rows]


def c_break_slab():
    """The pseudo-2D slab of the conveying pipes (z one diameter thick,
    particles held in the mid-plane): 100 particles, wall impacts at
    10-16 m/s and particle impacts of the rebounding pieces on a second
    row; pieces leave through an outlet region. No atom lost, every piece
    in the mid-plane, insertion overlap within overlap_max, the mass of
    particles + fines + outlet equal to the initial mass to 1e-12 on every
    thermo row, one log row per event, kinetic energy never above the
    initial."""
    text, d = must_run('break_slab.in', 'slab')
    rows = rows_of(text)
    ev = events(os.path.join(d, 'events.txt'))
    last = rows[-1]
    m0 = rows[0]['mtot']
    chips, frags = int(last['brk[1]']), int(last['brk[2]'])
    lost = max(abs(r['brk[15]']) for r in rows)
    check(lost == 0 and last['Atoms'] > 0 and frags >= 50 and chips >= 50,
          'slab: %d chipping + %d fragmentation events, %d pieces inserted, '
          '%d particles at the end, no atom lost (largest atom-count '
          'deficit %d over %d thermo rows)' %
          (chips, frags, last['brk[3]'], last['Atoms'], lost, len(rows)))
    frames = read_dump(os.path.join(d, 'slab.dump'))
    zdev = max(abs(a['z'] - SLAB_Z0) for f in frames.values() for a in f)
    vz = max(abs(a['vz']) for f in frames.values() for a in f)
    n = sum(len(f) for f in frames.values())
    check(zdev < 1e-12 and vz == 0.0,
          'slab: every particle in the mid-plane, max |z - z0| = %.1e m '
          '(< 1e-12), max |vz| = %.1e (%d particle records in %d frames)' %
          (zdev, vz, n, len(frames)))
    ovl = max((e['protrusion'] for e in ev if e['mech'] > 0), default=0.0)
    check(last['brk[7]'] <= 0.01 and ovl <= 0.01 and last['brk[6]'] == 0,
          'slab: largest overlap at insertion / smaller diameter %.4f '
          '(logged %.4f; bound overlap_max 0.01), %d events dropped' %
          (last['brk[7]'], ovl, last['brk[6]']))
    scales = [e['scale'] for e in ev if e['mech'] > 0]
    check(last['brk[13]'] < 0.5,
          'slab: largest overlap of a growing piece / smaller diameter '
          '%.3f (growth pauses above grow_max 0.05; the rest is impacts on '
          'pieces at up to 25 m/s with k = 5e3 N/m); pieces inserted at '
          '%.3f-%.3f of their size, %d still growing at the end' %
          (last['brk[13]'], min(scales), max(scales), last['brk[14]']))
    worst_fix = max(abs(r['brk[12]']) for r in rows)
    worst = max(abs(r['mtot'] + r['brk[4]'] + r['brk[9]'] - m0) / m0
                for r in rows)
    check(worst <= 1e-12 and worst_fix <= 1e-12 and last['brk[9]'] > 0 and
          last['brk[10]'] > 0 and last['brk[4]'] > 0 and
          last['brk[11]'] == m0,
          'slab: mass balance on all %d thermo rows: max |M_particles + '
          'fines + outlet - M0| / M0 = %.1e (fix\'s own %.1e; <= 1e-12); '
          'M0 %.6e kg, fines %.4e kg, outlet %.4e kg (%d particles), %d '
          'deleted as all fines' % (len(rows), worst, worst_fix, m0,
                                    last['brk[4]'], last['brk[9]'],
                                    last['brk[10]'], last['brk[5]']))
    nlog = sum(1 for e in ev)
    fines = sum(e['fines'] for e in ev)
    check(nlog == chips + frags + int(last['brk[6]']) and
          abs(fines - last['brk[4]']) <= 1e-12 * m0,
          'slab: %d log rows = %d events; logged fines %.6e kg = counter '
          '%.6e kg' % (nlog, chips + frags + int(last['brk[6]']), fines,
                       last['brk[4]']))
    first = min(e['step'] for e in ev)
    ek0 = rows[0]['ek']
    ekmax = max(r['ek'] for r in rows if r['Step'] >= first)
    check(ekmax <= ek0,
          'slab: kinetic energy (translation + rotation) after the first '
          'event at most %.6e J, never above the initial %.6e J' %
          (ekmax, ek0))


def slab_single(v, mesh):
    text, d = must_run('break_slab_single.in', 'slab_single_%g_%d' %
                       (v, mesh), v=v, mesh=mesh)
    rows = rows_of(text)
    ev = events(os.path.join(d, 'events.txt'))
    frames = read_dump(os.path.join(d, 'single.dump'))
    return rows, ev, frames[max(frames)]


def c_break_slab_mesh():
    """A particle in a slab (mid-plane y = 0) hits the floor at 14 m/s
    (fragmentation) and 8 m/s (chipping): on a primitive wall and on an STL
    wall (two triangles, shared edge under the particle) the same event,
    the same pieces in the same places; pieces in the plane, grown to their
    true size; kinetic energy after the event at most the mother's before
    plus 0.5 m0 (10 grow_speed)^2."""
    gs = 0.1
    for v in (14, 8):
        res = {}
        for mesh in (0, 1):
            res[mesh] = slab_single(v, mesh)
        (rp, ep, fp), (rm, em, fm) = res[0], res[1]
        label = 'slab impact at %g m/s' % v
        ok = len(ep) == 1 and len(em) == 1
        check(ok, '%s: one event on each wall (primitive %d, mesh %d)' %
              (label, len(ep), len(em)))
        if not ok:
            continue
        a, b = ep[0], em[0]
        same = a['step'] == b['step'] and a['mech'] == b['mech'] and \
            a['npieces'] == b['npieces']
        worst = max(abs(a[k] - b[k]) / max(abs(a[k]), 1e-30)
                    for k in ('vs', 'dm', 'ds', 'drem', 'scale'))
        check(same and worst < 1e-9 and a['partner'] < 0,
              '%s: STL wall gives the primitive wall\'s event (step %d, %s, '
              'v_s %.6f m/s, %d pieces of d_s %.4e m, scale %.4f; max rel. '
              'diff %.1e)' % (label, a['step'], 'chipping' if a['mech'] == 1
                              else 'fragmentation', a['vs'], a['npieces'],
                              a['ds'], a['scale'], worst))
        pa = sorted((r['x'], r['y'], r['z'], r['radius']) for r in fp)
        pb = sorted((r['x'], r['y'], r['z'], r['radius']) for r in fm)
        dx = max(max(abs(p - q) for p, q in zip(u, w))
                 for u, w in zip(pa, pb)) if len(pa) == len(pb) else 1.0
        check(len(pa) == len(pb) and dx < 1e-9,
              '%s: final state equal on both walls (%d particles, max '
              '|difference| %.1e m)' % (label, len(pa), dx))
        ydev = max(abs(r['y']) for r in fp + fm)
        check(ydev < 1e-12 and rp[-1]['brk[14]'] == 0 and
              rp[-1]['brk[13]'] <= 0.05,
              '%s: pieces in the plane (max |y| = %.1e m), all grown to '
              'their true size by the end, largest overlap while growing '
              '%.4f (grow_max 0.05)' % (label, ydev, rp[-1]['brk[13]']))
        for mesh, rows in ((0, rp), (1, rm)):
            step = a['step']
            before = [r['ek'] for r in rows if r['Step'] < step][-1]
            after = max(r['ek'] for r in rows if r['Step'] >= step)
            m0 = rows[0]['mtot']
            margin = 0.5 * m0 * (10 * gs) ** 2
            check(after <= before + margin,
                  '%s, %s wall: kinetic energy after the event at most '
                  '%.6e J vs %.6e J before (+%.2e J, margin 0.5 m0 (10 '
                  'grow_speed)^2 = %.2e J)' %
                  (label, 'mesh' if mesh else 'primitive', after, before,
                   after - before, margin))
            mass = max(abs(r['mtot'] - m0) / m0 for r in rows)
            check(mass < 1e-14, '%s, %s wall: mass conserved, max rel. '
                  'error %.1e' % (label, 'mesh' if mesh else 'primitive',
                                  mass))


def c_break_start():
    """start: the wall impacts before it make no event; afterwards the
    later impacts break."""
    ts = 6e-4
    text, d = must_run('break_slab.in', 'slab_start', start=ts, nrun=8000)
    ev = events(os.path.join(d, 'events.txt'))
    rows = rows_of(text)
    t0 = min(e['time'] for e in ev) if ev else -1
    onset = min(e['onset'] for e in ev) * 2e-7 if ev else -1
    n = int(rows[-1]['brk[1]'] + rows[-1]['brk[2]'])
    check(len(ev) > 0 and t0 >= ts and onset >= ts and len(ev) == n,
          'start %g s: %d events, none before it (first at %.6g s, earliest '
          'impact onset %.6g s); log rows = count %d' %
          (ts, len(ev), t0, onset, n))
    text0, d0 = must_run('break_slab.in', 'slab_nostart', nrun=8000)
    ev0 = events(os.path.join(d0, 'events.txt'))
    early = sum(1 for e in ev0 if e['time'] < ts)
    check(early > 0, 'start 0: %d events before %g s (the impacts the '
          'start time suppresses)' % (early, ts))


def c_break_serial():
    """On 2 processors the fix refuses to run and says why."""
    import shutil
    mpirun = shutil.which('mpirun')
    if not mpirun:
        raise SystemExit('mpirun not found')
    d = os.path.join(ARGS.work, 'np2')
    os.makedirs(d, exist_ok=True)
    cmd = [mpirun, '--allow-run-as-root', '--oversubscribe', '-np', '2',
           ARGS.exe, '-in', os.path.join(ARGS.sdir, 'break_single.in'),
           '-log', os.path.join(d, 'log.lammps'), '-var', 'sdir',
           ARGS.sdir, '-var', 'out', d, '-var', 'v', '8']
    p = subprocess.run(cmd, cwd=d, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True,
                       errors='replace', timeout=300)
    err = [l for l in p.stdout.splitlines() if l.startswith('ERROR')]
    check(p.returncode != 0 and len(err) >= 1 and
          'breakage/ghadiri is serial' in err[0] and
          'processor' in err[0],
          '2 processors: refused with the reason: %s' %
          (err[0] if err else 'NO ERROR'))


# ---------------------------------------------------------------- bad input
BAD = [
    ('wall/electrostatic', 'mode constant direction 0 0 -1', "'lambda'"),
    ('wall/electrostatic', 'lambda -1 mode constant direction 0 0 -1',
     "'lambda'"),
    ('wall/electrostatic', 'lambda 1 mode sphere', "'mode'"),
    ('wall/electrostatic', 'lambda 1 direction 0 0 1', "'mode'"),
    ('wall/electrostatic', 'lambda 1 mode constant', "'direction'"),
    ('wall/electrostatic', 'lambda 1 mode twowalls axis x lo 0.01 hi -0.01',
     "'lo'"),
    ('wall/electrostatic', 'lambda 1 mode twowalls axis x lo -0.01',
     "'hi'"),
    ('wall/electrostatic',
     'lambda 1 mode constant direction 0 0 1 radius 0.01', "radius"),
    ('wall/electrostatic', 'lambda 1 mode cylinder point 0 0 0 axis 0 0 1',
     "'radius'"),
    ('wall/electrostatic',
     'lambda 1 mode constant direction 0 0 1 coulomb yes', "'charge'"),
    ('wall/electrostatic',
     'lambda 1 mode constant direction 0 0 1 charge 1e-9', "'coulomb yes'"),
    ('wall/electrostatic', 'lambda 1 mode constant direction 0 0 1 foo 1',
     "'foo'"),
    ('rolling/cdt', 'kn 5000', "'mu_r'"),
    ('rolling/cdt', 'mu_r -1e-5 kn 5000', "'mu_r'"),
    ('rolling/cdt', 'mu_r 5e-5', "'kn'"),
    ('rolling/cdt', 'mu_r 5e-5 kn pair kn_wall 1000', "'kn_wall'"),
    ('rolling/cdt', 'mu_r 5e-5 kn 5000 wall box 0 0 0 0 0 1 ', "'wall'"),
    ('rolling/cdt', 'mu_r 5e-5 kn 5000 law spin', "'law'"),
    ('breakage/ghadiri', 'v_chip 13 v_frag 4', "'v_frag'"),
    ('breakage/ghadiri', 'coeff -2e-4', "'coeff'"),
    ('breakage/ghadiri', 'd_cut -1', "'d_cut'"),
    ('breakage/ghadiri', 'v_chip abc', "'v_chip'"),
    ('breakage/ghadiri', 'particles maybe', "'particles'"),
    ('breakage/ghadiri', 'plane w 0.001', "'plane'"),
    ('breakage/ghadiri', 'plane z', "'plane'"),
    ('breakage/ghadiri', 'plane z abc', "'plane'"),
    ('breakage/ghadiri', 'plane z 1.0', "'plane'"),
    ('breakage/ghadiri', 'start -1', "'start'"),
    ('breakage/ghadiri', 'outlet nosuchregion', "'outlet'"),
    ('breakage/ghadiri', 'grow_speed 0', "'grow_speed'"),
    ('breakage/ghadiri', 'grow_max -0.1', "'grow_max'"),
    ('breakage/ghadiri', 'file a.txt log b.txt', "'log'"),
    ('breakage/ghadiri', 'splay 1', "'splay'"),
]


def c_bad_input():
    base = open(os.path.join(ARGS.sdir, 'bad_base.in')).read()
    for k, (style, args, word) in enumerate(BAD):
        path = os.path.join(ARGS.work, 'bad_%02d.in' % k)
        with open(path, 'w') as f:
            f.write(base + '\nfix x all %s %s\nrun 1\n' % (style, args))
        text, rc, _ = run(path, 'bad_%02d' % k)
        err = [l for l in text.splitlines() if l.startswith('ERROR')]
        check(len(err) == 1 and word in err[0],
              'bad input "fix %s %s": error names %s: %s' %
              (style, args, word, err[0] if err else 'NO ERROR'))


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument('check')
    ap.add_argument('--exe', required=True)
    ap.add_argument('--sdir', required=True)
    ap.add_argument('--work', required=True)
    ARGS = ap.parse_args()
    ARGS.sdir = os.path.abspath(ARGS.sdir)
    ARGS.work = os.path.abspath(os.path.join(ARGS.work, ARGS.check))
    os.makedirs(ARGS.work, exist_ok=True)
    globals()['c_' + ARGS.check]()
    if FAILS:
        print('%d check(s) failed' % len(FAILS))
        sys.exit(1)
    print('all checks passed')


if __name__ == '__main__':
    main()
