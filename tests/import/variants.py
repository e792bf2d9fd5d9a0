#!/usr/bin/python3
"""Parameter variants of the shared Hopsan cases (issue 22, section 1).

Each shared model is run at its own parameters and at variants with parameters moved by
30-50 %, and every run is checked for what holds without Hopsan: no NaN, the model's own
limits, steady states and component laws against hand calculations, and the direction in
which a variant moves a result against the model's own run. Hopsan's references are not
used: they exist only at the shared parameters.

    variants.py HOPLITE CASES_DIR [CASE ...]      (all cases without CASE)

Prints one line per check ("ok" or "FAIL") with the figures and exits 1 if any failed.
"""

import csv
import io
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

HOPLITE = None
CASES = None


class Run:
    """The logged results of one run: time and each variable by full hoplite name."""

    def __init__(self, text):
        # hoplite's CSV: a comment line (run id, complete), names, units, then samples
        rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith('#')]
        head = rows[0]
        data = [r for r in rows[2:] if r]  # row 1 holds the units
        self.cols = {}
        for k, name in enumerate(head):
            self.cols[name] = [float(r[k]) for r in data]
        self.t = self.cols['time']

    def __getitem__(self, name):
        if name not in self.cols:
            raise KeyError('no logged variable %r (have %s...)' % (name, sorted(self.cols)[:8]))
        return self.cols[name]

    def at(self, name, t):
        """The value of the sample nearest to time t."""
        k = min(range(len(self.t)), key=lambda i: abs(self.t[i] - t))
        return self[name][k]

    def window(self, name, t0, t1):
        return [v for tt, v in zip(self.t, self[name]) if t0 <= tt <= t1]

    def finite(self):
        return all(math.isfinite(v) for col in self.cols.values() for v in col)


def nominal(case):
    """Parameter values of the model as imported (component.param -> text), including the
    system parameters by name."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, 'm.xml')
        subprocess.run([HOPLITE, 'import', os.path.join(CASES, case, 'model.hmf'), '-o', out],
                       check=True, capture_output=True)
        root = ET.parse(out).getroot()
    vals = {}

    def walk(e, pre):
        for c in e:
            if c.tag == 'component':
                for p in c.findall('param'):
                    vals[pre + c.get('name') + '.' + p.get('name')] = p.get('value')
            elif c.tag == 'parameters':
                for p in c:
                    vals[pre + p.get('name')] = p.get('value')
            elif c.tag in ('subsystem', 'system'):
                walk(c, pre + c.get('name') + '.')
    walk(root, '')
    return vals


def run(case, sets=None, extra=()):
    args = [HOPLITE, 'run', os.path.join(CASES, case, 'model.hmf'), '--csv', '-']
    for k, v in (sets or {}).items():
        args += ['--set', '%s=%.17g' % (k, v)]
    args += list(extra)
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError('hoplite run %s %s failed (%d): %s' % (case, sets, p.returncode,
                                                                   p.stderr.strip()))
    return Run(p.stdout)


def values(vals, factors=None):
    """The numbers of a run: every parameter of `vals` with `factors` applied; a value that
    names a system parameter (Hopsan models write "Force", "k_p") is that parameter's value,
    looked up in the component's own system and then the ones around it."""
    factors = factors or {}
    out = {}

    def num(key, seen=()):
        if key in out:
            return out[key]
        text = vals[key]
        try:
            x = float(text)
        except ValueError:
            scope = key.split('.')[:-2]
            while True:
                name = '.'.join(scope + [text])
                if name in vals and name not in seen:
                    x = num(name, seen + (key,))
                    break
                if not scope:
                    raise
                scope = scope[:-1]
        x *= factors.get(key, 1.0)
        out[key] = x
        return x
    for k in vals:
        num(k)
    return out


def scaled(vals, factors):
    """--set values: each named parameter times its factor."""
    v = values(vals)
    return {k: v[k] * f for k, f in factors.items()}


RESULTS = []


def check(cond, what):
    RESULTS.append(bool(cond))
    print('%s  %s' % ('ok  ' if cond else 'FAIL', what))
    return cond


def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def common(case, label, r, lo_hi=()):
    """Checks every run gets: finite values, and each (variable, lo, hi) within bounds."""
    check(r.finite(), '%s %s: all %d logged variables finite' % (case, label, len(r.cols)))
    for name, lo, hi in lo_hi:
        v = r[name]
        check(min(v) >= lo and max(v) <= hi,
              '%s %s: %s within [%g, %g] (seen %.6g .. %.6g)' % (case, label, name, lo, hi,
                                                                 min(v), max(v)))


def turb(ks, p1, p2):
    """Turbulent flow p1 -> p2 through coefficient ks, between stiff pressures."""
    dp = p1 - p2
    return math.copysign(ks * math.sqrt(abs(dp)), dp)


def edge_k(vals, valve, f='f'):
    """C_q*f*pi*d*sqrt(2/rho) of a spool valve's edge, (m^3/s)/(m*Pa^0.5)."""
    g = lambda p: float(vals[valve + '.' + p])
    return g('C_q') * g(f) * math.pi * g('d') * math.sqrt(2.0 / g('rho'))


# ----------------------------------------------------------------------------- cases ----

def case_bouncing_ball():
    """A 1 kg ball (viscous drag B) falls 10 m under F = 9.81 N onto a stiff spring and a
    wall. Hand: x(t) = 10 - (F/B)*(t - (m/B)*(1 - exp(-B*t/m))) until it meets the spring at
    x = 0 with v = (F/B)*(1 - exp(-B*t/m)); the spring (k) then stops it at
    x = -(F + sqrt(F^2 + k*m*v^2))/k (energy, drag neglected over the 3 ms contact)."""
    c = 'bouncing-ball'
    vals = nominal(c)
    out = {}
    for label, fac in [('own', {}), ('F x1.4', {'Force_Source.F': 1.4}),
                       ('B x1.5', {'Mass.B': 1.5})]:
        p = values(vals, fac)
        r = run(c, scaled(vals, fac), ['--stop', '4', '--samples', '40001'])
        common(c, label, r)
        F, B, m, k = p['Force_Source.F'], p['Mass.B'], p['Mass.m'], p['Translational_Spring.k']
        x = lambda t: 10.0 - (F / B) * (t - (m / B) * (1.0 - math.exp(-B * t / m)))
        lo, hi = 0.0, 10.0
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if x(mid) > 0.0 else (lo, mid)
        tc = lo
        vc = (F / B) * (1.0 - math.exp(-B * tc / m))
        pos = r['Position_Transducer.out']
        k0 = next(i for i, v in enumerate(pos) if v <= 0.0)
        check(abs(r.t[k0] - tc) <= 2e-4,
              '%s %s: first contact at %.4f s, hand %.4f s' % (c, label, r.t[k0], tc))
        k1 = next(i for i in range(k0, len(pos)) if pos[i] > 0.0)
        dmax = -min(pos[k0:k1])
        dhand = (F + math.sqrt(F * F + k * m * vc * vc)) / k
        check(rel(dmax, dhand) < 0.02,
              '%s %s: spring compressed by %.5g m at the first impact, hand %.5g m (%.3g %%)'
              % (c, label, dmax, dhand, 100 * rel(dmax, dhand)))
        out[label] = r.t[k0]
    check(out['F x1.4'] < out['own'] < out['B x1.5'],
          '%s: a heavier pull meets the wall earlier, more drag later (%.4f < %.4f < %.4f s)'
          % (c, out['F x1.4'], out['own'], out['B x1.5']))


def openings(kind, xv, xmax, ov):
    """Path openings (m) of a spool valve at spool position xv: dict path -> opening.
    ov holds the overlaps x_pa, x_pb, x_at, x_bt of a 4/3 valve (negative = underlap)."""
    if kind == '22':
        return {'PA': max(xv, 0.0)}
    if kind == '32':
        return {'PA': max(xv, 0.0), 'AT': max(xmax - xv, 0.0)}
    if kind == '42':
        return {'PA': xv, 'BT': xv, 'PB': xmax - xv, 'AT': xmax - xv}
    return {'PA': max(xv - ov['x_pa'], 0.0), 'PB': max(-xv - ov['x_pb'], 0.0),
            'AT': max(-xv - ov['x_at'], 0.0), 'BT': max(xv - ov['x_bt'], 0.0)}


def valve_law(c, label, r, vals, valve, kind, ports, ideal=True):
    """Per sample: the flow out of each of the valve's ports given in `ports` equals the sum
    of its paths' turbulent flows K_ij*x_ij*sqrt(dp) (K = C_q*f_ij*pi*d*sqrt(2/rho)) at the
    logged spool position and node pressures. Each path is solved against the lines on its
    own, so the law holds with the node pressures exactly when the ports meet ideal sources
    (ideal), or when at most one path is open at each port: with volumes at the ports, the
    underlap band of a 4/3 spool (two paths open at a port) is left out. vals: the run's
    parameter values."""
    g = lambda n: float(vals[valve + '.' + n])
    ov = {k: g(k) for k in ('x_pa', 'x_pb', 'x_at', 'x_bt')} if kind == '43' else {}
    xmax = g('x_vmax')
    kf = {}
    for path in ('PA', 'PB', 'AT', 'BT'):
        f = 'f' if kind in ('22', '32') else 'f_' + path.lower()
        if valve + '.' + f in vals:
            kf[path] = edge_k(vals, valve, f)
    p = {x: r[valve + '.P' + x + '.p'] for x in 'PABT' if valve + '.P' + x + '.p' in r.cols}
    worst = 0.0
    band = max([-x for x in ov.values()] + [0.0])  # underlap: two paths open at a port
    for i in range(1, len(r.t)):
        if kind == '43' and abs(r[valve + '.xv'][i]) <= band and not ideal:
            continue
        x = openings(kind, r[valve + '.xv'][i], xmax, ov)
        q = {path: turb(kf[path] * x[path], p[path[0]][i], p[path[1]][i]) for path in x}
        want = {'A': q.get('PA', 0.0) - q.get('AT', 0.0), 'B': q.get('PB', 0.0) - q.get('BT', 0.0),
                'T': q.get('AT', 0.0) + q.get('BT', 0.0), 'P': -q.get('PA', 0.0) - q.get('PB', 0.0)}
        for port in ports:
            got = r[valve + '.P' + port + '.q'][i]
            scale = max(abs(v) for v in q.values()) or 1.0
            worst = max(worst, abs(got - want[port]) / scale)
    check(worst < 1e-9, '%s %s: port flows %s equal the turbulent law of each opened path at '
          'every sample (worst %.2g of the largest path flow)' % (c, label, ','.join(ports), worst))


def case_valve(c, valve, kind, ports, sensor, variants, hold, hand):
    """A directional valve between ideal pressure sources: the law at every sample, the flow
    at a hold against the hand value q = C_q*f*pi*d*x*sqrt(2*dp/rho), and each variant's
    ratio to the model's own flow there (hand: d, f and sqrt(dp) enter linearly)."""
    vals = nominal(c)
    base = None
    for label, fac, ratio in [('own', {}, 1.0)] + variants:
        r = run(c, scaled(vals, fac))
        common(c, label, r)
        v = values(vals, fac)
        valve_law(c, label, r, v, valve, kind, ports)
        q = r.at(sensor, hold)
        qh = hand(v)
        check(rel(q, qh) < 1e-6, '%s %s: %s at t = %g s is %.9g m^3/s, hand %.9g' %
              (c, label, sensor, hold, q, qh))
        if base is None:
            base = q
        else:
            check(rel(q / base, ratio) < 1e-6, '%s %s: flow ratio to the own model %.6f, '
                  'hand %.6f' % (c, label, q / base, ratio))


def kx(v, valve, f, x):
    g = lambda n: v[valve + '.' + n]
    return g('C_q') * g(f) * math.pi * g('d') * x * math.sqrt(2.0 / g('rho'))


def case_22_on_off():
    """Hopsan's 2/2 on/off valve test: 10 bar -> valve -> 1 bar, open until t = 1 s."""
    V = '_2_2_On_Off_Valve'
    src = 'C_type_Multi_Port_Pressure_Source.p'
    case_valve('hydraulic-22-on-off-valve-test', V, '22', 'PA', 'Flow_Rate_Transducer.out',
               [('d x1.4', {V + '.d': 1.4}, 1.4),
                ('supply x1.5', {src: 1.5}, math.sqrt((15e5 - 1e5) / 9e5))],
               0.9, lambda v: kx(v, V, 'f', v[V + '.x_vmax']) * math.sqrt(v[src] - 1e5))


def case_22_valve():
    """Hopsan's proportional 2/2 valve test: 10 bar -> valve (spool 5 mm at t = 8 s, the
    command 0.01 - 0.01 held after its pulse and rate limit) -> 1 bar tank."""
    V = '_2_2_Directional_Valve'
    src = 'C_type_Multi_Port_Pressure_Source.p'
    case_valve('hydraulic-22-valve-test', V, '22', 'PA', 'Flow_Rate_Transducer.out',
               [('d x0.6', {V + '.d': 0.6}, 0.6),
                ('supply x1.4', {src: 1.4}, math.sqrt((14e5 - 1e5) / 9e5))],
               9.5, lambda v: kx(v, V, 'f', 0.01) * math.sqrt(v[src] - 1e5))


def case_32_on_off():
    """Hopsan's 3/2 on/off valve test: P 10 bar, A 5 bar, T 0 bar; open (P -> A) until
    t = 1 s, then A -> T."""
    V = '_3_2_On_Off_Valve'
    src = 'C_type_Multi_Port_Pressure_Source.p'
    case_valve('hydraulic-32-on-off-valve-test', V, '32', 'PAT', 'Flow_Rate_Transducer.out',
               [('d x1.4', {V + '.d': 1.4}, 1.4),
                ('supply x1.5', {src: 1.5}, math.sqrt((15e5 - 5e5) / 5e5))],
               0.9, lambda v: kx(v, V, 'f', v[V + '.x_vmax']) * math.sqrt(v[src] - 5e5))


def case_42_on_off():
    """Hopsan's 4/2 on/off valve test: P 10 bar, A and B 5 bar, T 0 bar; P -> A and B -> T
    until t = 1 s, then P -> B and A -> T."""
    V = '_4_2_On_Off_Valve'
    src = 'C_type_Multi_Port_Pressure_Source.p'
    case_valve('hydraulic-42-on-off-valve-test', V, '42', 'PABT', 'Flow_Rate_Transducer.out',
               [('d x0.6', {V + '.d': 0.6}, 0.6),
                ('supply x1.5', {src: 1.5}, math.sqrt((15e5 - 5e5) / 5e5))],
               0.9, lambda v: kx(v, V, 'f_pa', v[V + '.x_vmax']) * math.sqrt(v[src] - 5e5))


def case_43_valve():
    """Hopsan's 4/3 valve test: P 200 bar, A and B 100 bar, T 1 bar, the spool command ramped
    from -1 to +1 mm over 1 s (rate r = 2 mm/s), 0.1 mm underlap on every edge. The spool
    (second order, omega_h, delta_h) lags a ramp by 2*delta_h/omega_h*r, and the flow sensor
    reports the previous step: at t = 1 s it sees P -> A open by
    1 mm - r*(2*delta_h/omega_h + dt) + 0.1 mm."""
    c = 'hydraulic-43-valve-test'
    V = '_4_3_Servo_Valve'
    src = 'C_type_Pressure_Source_2.p'
    case_valve(c, V, '43', 'PABT', 'Flow_Sensor.out',
               [('d x1.4', {V + '.d': 1.4}, 1.4),
                ('supply x0.7', {src: 0.7}, math.sqrt((140e5 - 100e5) / 100e5))],
               1.0, lambda v: kx(v, V, 'f_pa', 1e-3 - 2e-3 * (2.0 * v[V + '.delta_h'] /
                                                             v[V + '.omega_h'] + 1e-3) -
                                 v[V + '.x_pa']) * math.sqrt(v[src] - 100e5))


def pump_loop(c, pump, orifice, vol, leak, rate, gain_of, variants):
    """A pump circulating oil between two equal closed volumes through a laminar orifice,
    its drive (speed or displacement setting) ramped at `rate` from t = 0 to 10 s, through 0
    at t = 5 s. Hand: oil is conserved, p1 + p2 = 2 bar (the start pressures); while neither
    side is at vacuum the pressure rise is quasi-steady, p2 - p1 = G*(u(t) - rate*tau) with
    G = gain_of(v)/(Kc + C_leak) and the lag tau = V/(2*beta*(Kc + C_leak)), u(t) the drive
    one step back (the sensors report the previous step); the low side reaches vacuum when
    that rise is 2 bar. Variants scale G by hand."""
    vals = nominal(c)
    base = None
    for label, fac, ratio in [('own', {}, 1.0)] + variants:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        p1, p2 = r['Pressure_Transducer_%s.out' % pump[1]], r['Pressure_Transducer_%s.out' % pump[2]]
        common(c, label, r, [('Pressure_Transducer_%s.out' % pump[1], 0.0, 2e5 * (1 + 1e-9)),
                             ('Pressure_Transducer_%s.out' % pump[2], 0.0, 2e5 * (1 + 1e-9))])
        tot = max(abs(a + b - 2e5) for a, b in zip(p1, p2))
        check(tot < 1e-6, '%s %s: p1 + p2 stays 2 bar (oil conserved), worst %.3g Pa' %
              (c, label, tot))
        kc = v[orifice + '.Kc'] + v[pump[0] + '.' + leak]
        g = gain_of(v) / kc
        tau = v[vol + '.V'] / (2.0 * v[vol + '.beta_e'] * kc)
        dt = r.t[1] - r.t[0]
        # the stretch around t = 5 s (drive 0) with neither side near vacuum: after a side
        # has been at vacuum the circuit rings for a while, which is not quasi-steady
        k5 = min(range(len(r.t)), key=lambda i: abs(r.t[i] - 5.0))
        lo = next(i for i in range(k5, -1, -1) if min(p1[i], p2[i]) < 1e4) + 1
        hi = next((i for i in range(k5, len(r.t)) if min(p1[i], p2[i]) < 1e4), len(r.t))
        worst, n = 0.0, 0
        for t, a, b in zip(r.t[lo:hi], p1[lo:hi], p2[lo:hi]):
            u = -rate * 5.0 + rate * (t - 1e-3)  # the drive, one 1 ms step back
            want = g * (u - rate * tau)
            worst = max(worst, abs((b - a) - want) / 2e5)
            n += 1
        check(n > 100 and worst < 2e-3, '%s %s: p2 - p1 = G*(u - rate*tau) at %d samples, '
              'worst %.2g of 2 bar (G = %.6g Pa per unit, tau = %.3g ms)' %
              (c, label, n, worst, g, 1e3 * tau))
        # cavitation: the low side reaches vacuum when G*(u - rate*tau) = 2 bar
        t_cav = 5.0 + (2e5 / g + rate * tau) / rate + 1e-3
        k = next((i for i, x in enumerate(p1) if r.t[i] > 5.0 and x == 0.0), None)
        if t_cav < 10.0:
            check(k is not None and abs(r.t[k] - t_cav) < 2 * dt,
                  '%s %s: the suction side reaches vacuum at %.4f s, hand %.4f s' %
                  (c, label, r.t[k] if k is not None else float('nan'), t_cav))
        if base is None:
            base = g
        else:
            check(rel(g / base, ratio) < 1e-9, '%s %s: gain ratio %.6f, hand %.6f' %
                  (c, label, g / base, ratio))


def case_fixed_pump():
    """Hopsan's fixed-displacement pump test: speed ramped -10 .. 10 rad/s."""
    P = 'Q_type_Fixed_Displacement_Pump'
    pump_loop('hydraulic-fixed-displacement-pump-test', (P, '2', '3'), 'Laminar_Orifice_1',
              'Hydraulic_Volume_2', 'C_lp', 2.0, lambda v: v[P + '.D_p'] / (2.0 * math.pi),
              [('D_p x1.4', {P + '.D_p': 1.4}, 1.4),
               ('Kc x0.6', {'Laminar_Orifice_1.Kc': 0.6}, (3e-10 + 1e-12) / (1.8e-10 + 1e-12))])


def case_variable_pump():
    """Hopsan's variable-displacement pump test: setting eps ramped -1 .. 1 at 10 rad/s."""
    P = 'Q_Type_Variable_Displacement_Pump'
    pump_loop('hydraulic-variable-displacement-pump-test', (P, '4', '5'), 'Laminar_Orifice_2',
              'Hydraulic_Volume_4', 'K_cp', 0.2,
              lambda v: v[P + '.D_p'] * v[P + '.omega_p'] / (2.0 * math.pi),
              [('omega_p x1.5', {P + '.omega_p': 1.5}, 1.5),
               ('Kc x1.4', {'Laminar_Orifice_2.Kc': 1.4}, (3e-10 + 1e-12) / (4.2e-10 + 1e-12))])


def case_accumulator():
    """Hopsan's accumulator test: a sine flow (amplitude y_A, 0.1 Hz) into a 1 L volume and a
    gas accumulator (V0, precharge p0, kappa). Hand, at every sample: the gas law
    pa*Va^kappa = p0*V0^kappa, and the oil balance: the integrated inflow (the integrator)
    equals the oil in the accumulator plus the oil compressed into the volume,
    V_oil + V/beta*(p - 1 bar). At the peak of the integral I the pressure solves
    p*(V0 - (I - V/beta*(p - 1 bar)))^kappa = p0*V0^kappa (the accumulator is quasi-static:
    its inlet drop q/Kca is a few hundred Pa)."""
    c = 'hydraulic-ackumulator-test'
    A = 'Gas_Accumulator'
    vals = nominal(c)
    peaks = {}
    for label, fac in [('own', {}), ('p0 x0.7', {A + '.p0': 0.7}),
                       ('y_A x1.4', {'Sine_Wave.y_A': 1.4})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        # xmp in [0, 1] to the rounding of Hopsan's limited Newton step (1e-9 slope)
        common(c, label, r, [(A + '.xmp', -1e-12, 1.0), ('Pressure_Transducer.out', 0.0, 1e9)])
        v0, p0, kap = v[A + '.V0'], v[A + '.p0'], v[A + '.kappa']
        vol = v['Hydraulic_Volume_Multi_Port.V'] / v['Hydraulic_Volume_Multi_Port.beta_e']
        gas = max(abs(pa * va ** kap / (p0 * v0 ** kap) - 1.0)
                  for pa, va in zip(r[A + '.pa'], r[A + '.Va']))
        # two damped Newton steps a step leave the gas law satisfied to about 1e-9
        check(gas < 1e-8, '%s %s: pa*Va^kappa = p0*V0^kappa at every sample (worst %.2g)' %
              (c, label, gas))
        integ, p = r['Integrator.out'], r['Pressure_Transducer.out']
        imax = max(integ)
        bal = max(abs(i - (vo + vol * (pp - 1e5))) for i, vo, pp in
                  zip(integ, r[A + '.V_oil'], p)) / imax
        check(bal < 0.01, '%s %s: inflow = oil stored + oil compressed, worst %.3g of the '
              'largest inflow' % (c, label, bal))
        lo, hi = 1e5, 1e9
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            oil = imax - vol * (mid - 1e5)
            f = mid * (v0 - oil) ** kap - p0 * v0 ** kap if oil < v0 else 1.0
            lo, hi = (mid, hi) if f < 0.0 else (lo, mid)
        k = integ.index(imax)
        peaks[label] = p[k]
        check(rel(p[k], lo) < 0.01, '%s %s: pressure at the largest stored volume %.6g Pa, '
              'hand %.6g Pa' % (c, label, p[k], lo))
    check(peaks['p0 x0.7'] < peaks['own'] < peaks['y_A x1.4'],
          '%s: a softer precharge stores the oil at a lower pressure, more oil at a higher one '
          '(%.4g < %.4g < %.4g Pa)' % (c, peaks['p0 x0.7'], peaks['own'], peaks['y_A x1.4']))


def case_pilot_check():
    """Hopsan's pilot-operated check valve test: p1 ramps 1 -> 31 bar over 0..3 s, p2 steps
    1 -> 21 bar at 4 s, the pilot ramps 1 -> 41 bar over 5..7 s (all ideal sources). Hand:
    the valve opens when p1 > p2 + p_f, or when p_pilot > (p1 - p2)/phi + p2 + p_f; open,
    q = K_s*sqrt|p1 - p2| (either way), closed, q = 0. Opening times by hand: forward at
    p1 = 1 bar + p_f, by the pilot at p_pilot = 10 bar/phi + 21 bar + p_f."""
    c = 'hydraulic-pilot-controlled-check-valve'
    V = 'Pilot_Operated_Check_Valve'
    vals = nominal(c)
    t_pilot = {}
    for label, fac in [('own', {}), ('phi x1.4', {V + '.phi': 1.4}),
                       ('p_f x1.3', {V + '.p_f': 1.3})]:
        r = run(c, scaled(vals, fac), ['--samples', '10001'])
        v = values(vals, fac)
        common(c, label, r)
        phi, pf, ks = v[V + '.phi'], v[V + '.p_f'], v[V + '.K_s']
        p1, p2, pp = r[V + '.P1.p'], r[V + '.P2.p'], r[V + '.P_PILOT.p']
        q, x = r[V + '.P2.q'], r[V + '.x']
        worst, wrong = 0.0, 0
        for i in range(1, len(r.t)):
            opened = p1[i] > p2[i] + pf or pp[i] > (p1[i] - p2[i]) / phi + p2[i] + pf
            if opened != (x[i] == 1.0):
                wrong += 1
            want = turb(ks, p1[i], p2[i]) if opened else 0.0
            worst = max(worst, abs(q[i] - want) / (ks * math.sqrt(40e5)))
        check(wrong <= 4 and worst < 1e-9, '%s %s: open exactly by the pilot law (%d samples '
              'differ, at the switching instants) and q = K_s*sqrt(dp) when open (worst %.2g)'
              % (c, label, wrong, worst))
        t1 = (1e5 + pf - 1e5) / 30e5 * 3.0
        k1 = next(i for i in range(len(r.t)) if x[i] == 1.0)
        check(abs(r.t[k1] - t1) < 2e-3, '%s %s: opens forward at %.4f s, hand %.4f s' %
              (c, label, r.t[k1], t1))
        tp = 5.0 + (10e5 / phi + 21e5 + pf - 1e5) / 40e5 * 2.0
        k2 = next(i for i in range(len(r.t)) if r.t[i] > 5.0 and x[i] == 1.0)
        check(abs(r.t[k2] - tp) < 2e-3, '%s %s: the pilot opens it at %.4f s, hand %.4f s' %
              (c, label, r.t[k2], tp))
        t_pilot[label] = r.t[k2]
    check(t_pilot['phi x1.4'] < t_pilot['own'] < t_pilot['p_f x1.3'],
          '%s: a larger pilot ratio opens it earlier, a stiffer spring later (%.4f < %.4f < '
          '%.4f s)' % (c, t_pilot['phi x1.4'], t_pilot['own'], t_pilot['p_f x1.3']))


def case_relief():
    """Hopsan's relief valve characteristics: a constant flow q into a 1 L volume that drains
    through a turbulent orifice (area 1e-6 m^2, 3e-7 m^2 from t = 0.5 s) and a relief valve
    (p_max, k_cs, k_cf, q_nom) to tanks at 1 bar. Hand, at the end of each hold: the flows
    balance, q = Cq*A*sqrt(2*dp/rho) + x*sqrt(dp), the valve on its static characteristic
    x*(Cs + Cf*dp) = p - p_max (Cs = sqrt(p_nom)/k_cs, Cf = 1/(k_cf*sqrt(p_nom)); the stiff
    form, which neglects the volume's Zc*x against sqrt(dp), a few per cent of x), so that
    p solves q = Cq*A*sqrt(2*dp/rho) + (p - p_max)/(Cs + Cf*dp)*sqrt(dp). Until the pressure
    first reaches p_max the valve passes nothing."""
    c = 'pressure-relief-valve-characteristics'
    RV, OR, SRC = 'Pressure_Relief_Valve', 'Turbulent_Orifice', 'Prescribed_Source_Q'
    vals = nominal(c)
    hold = {}
    for label, fac in [('own', {}), ('q x1.4', {SRC + '.q': 1.4}),
                       ('p_max x0.8', {RV + '.p_max': 0.8})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r, [(RV + '.P1.p', 0.0, 1e9)])
        pnom = 7e6
        cs, cf = math.sqrt(pnom) / v[RV + '.k_cs'], 1.0 / (v[RV + '.k_cf'] * math.sqrt(pnom))
        pmax, rho, cq = v[RV + '.p_max'], v[OR + '.rho'], v[OR + '.Cq']
        # while the volume fills, before the pressure first reaches p_max (later the spool
        # closes with its time constant when the pressure falls back)
        first = next(i for i, x in enumerate(r[RV + '.P1.p']) if x >= pmax)
        check(first > 10 and all(r[RV + '.P2.q'][i] == 0.0 for i in range(first)),
              '%s %s: no relief flow at the %d samples before the pressure reaches p_max' %
              (c, label, first))
        for t, area in ((0.49, 1e-6), (0.99, 3e-7)):
            q = v[SRC + '.q']
            qo, qr = r.at(OR + '.P1.q', t), r.at(RV + '.P2.q', t)
            check(rel(qo + qr, q) < 1e-9, '%s %s: at %g s the orifice and the valve pass the '
                  'inflow (%.9g + %.9g = %.9g m^3/s)' % (c, label, t, qo, qr, q))
            p = r.at(RV + '.P1.p', t)
            x = r.at(RV + '.xv', t)
            dp = p - 1e5
            static = x * (cs + cf * dp) / (p - pmax)
            check(abs(static - 1.0) < 0.05, '%s %s: at %g s x*(Cs + Cf*dp) = %.4f x (p - p_max)'
                  % (c, label, t, static))
            lo, hi = pmax, 1e9
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                d = mid - 1e5
                f = cq * area * math.sqrt(2.0 * d / rho) + (mid - pmax) / (cs + cf * d) * \
                    math.sqrt(d) - q
                lo, hi = (mid, hi) if f < 0.0 else (lo, mid)
            check(rel(p, lo) < 2e-4, '%s %s: at %g s p = %.7g Pa, hand %.7g Pa' %
                  (c, label, t, p, lo))
            hold[(label, t)] = p
    check(hold[('own', 0.99)] > hold[('own', 0.49)] and
          hold[('q x1.4', 0.49)] > hold[('own', 0.49)] > hold[('p_max x0.8', 0.49)],
          '%s: a smaller orifice or more flow raise the pressure, a lower setting lowers it' % c)


def ls_steady(v, pump, p_set, pt, kc):
    """Steady delivery pressure of hydraulic.ls_pump (Hopsan's pressure-controlled pump) into
    a laminar load Kc to pt, with the suction at pt: the regulator holds p2 = p_set - r_p*qp
    (qp the pump's flow before leakage), the load takes Kc*(p2 - pt) = qp - C_lp*(p2 - pt),
    so p2 = (p_set/r_p + (Kc + C_lp)*pt)/(1/r_p + Kc + C_lp)."""
    rp, clp = v[pump + '.r_p'], v[pump + '.C_lp']
    return (p_set / rp + (kc + clp) * pt) / (1.0 / rp + kc + clp)


def case_ls_pump():
    """Hopsan's variable pump with pressure control: the pump (margin p_dif over its PREF
    port, which a source steps from 0 to 100 bar at t = 1 s) delivers into a 1 L volume and a
    laminar load (Kc) to a 1 bar tank. Hand: the steady pressures before and after the step
    (ls_steady), the flow Kc*(p - 1 bar) and eps = q2/q_max (q_max at 125 rad/s) at most 1
    and above -C_lp*p/q_max (the leakage with no displacement); a larger margin raises both levels, a stiffer regulator (smaller r_p) brings them
    nearer to p_set, a larger load lowers them."""
    c = 'variable-pump-with-pressure-control'
    P, L = 'Variable_Pump_With_Pressure_Control', 'Laminar_Orifice'
    vals = nominal(c)
    lev = {}
    for label, fac in [('own', {}), ('p_dif x1.4', {P + '.p_dif': 1.4}),
                       ('r_p x0.6', {P + '.r_p': 0.6}), ('Kc x1.5', {L + '.Kc': 1.5})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        # eps = q2/q_max with q2 the flow after leakage: the regulator keeps the flow before
        # leakage in [0, q_max], so eps in [-C_lp*max(p2)/q_max, 1]
        pmax = max(r['Hydraulic_Volume.P1.p'])
        qmaxl = v[P + '.q_max'] * v[P + '.omega_p'] / 125.0
        common(c, label, r, [(P + '.eps', -v[P + '.C_lp'] * pmax / qmaxl - 1e-12, 1.0 + 1e-12),
                             ('Hydraulic_Volume.P1.p', 0.0, 1e9)])
        for t, pref in ((0.9, 0.0), (2.9, 1e7)):
            p = r.at('Hydraulic_Volume.P1.p', t)
            want = ls_steady(v, P, v[P + '.p_dif'] + pref, 1e5, v[L + '.Kc'])
            check(rel(p, want) < 1e-5, '%s %s: steady pressure at %g s %.7g Pa, hand %.7g Pa'
                  % (c, label, t, p, want))
            q = r.at(P + '.P2.q', t)
            check(rel(q, v[L + '.Kc'] * (want - 1e5)) < 1e-4,
                  '%s %s: pump flow at %g s %.6g m^3/s, hand Kc*(p - 1 bar) %.6g' %
                  (c, label, t, q, v[L + '.Kc'] * (want - 1e5)))
            lev[(label, t)] = p
    for t in (0.9, 2.9):
        o = lev[('own', t)]
        check(lev[('p_dif x1.4', t)] > o and lev[('r_p x0.6', t)] > o and lev[('Kc x1.5', t)] < o,
              '%s at %g s: margin x1.4 %.6g > own %.6g, r_p x0.6 %.6g > own, Kc x1.5 %.6g < own'
              % (c, t, lev[('p_dif x1.4', t)], o, lev[('r_p x0.6', t)], lev[('Kc x1.5', t)]))


def case_pc_pump_simple():
    """Hopsan's pressure-controlled pump (simple): a variable pump whose setting is
    eps = k_g*x1 (k_g the gain, x1 the control piston's position from the sensor) feeds a
    1 L volume with a load orifice (Kc_L: 1e-11, 5e-12 from t = 5 s); the volume reaches
    chamber 2 of a control cylinder through Kc1, the reference pressure (1 bar, 201 bar from
    t = 1 s) chamber 1 through Kc3, the chambers leak into each other (c_leak), a spring (k)
    holds the piston. Hand, at rest at the end of each hold: chamber 1 takes
    Kc3*(pref - p1) = c_leak*(p1 - p2), chamber 2 Kc1*(pL - p2) = -c_leak*(p1 - p2), so
    p1 - p2 = (pref - pL)/(1 + c_leak/Kc3 + c_leak/Kc1); the pump delivers the load and the
    leak out of chamber 2, k_g*x1*D_p*omega/(2*pi) = Kc_L*(pL - 1 bar) - c_leak*(p1 - p2);
    the piston force A*(p1 - p2) is the spring's force (its mean: the undamped TLM spring
    rings). Positions are not compared with k*x: the mass integrates its position from the
    forces while the spring integrates the velocity, and the violent start (both chambers at
    200 bar) leaves them some 40 um apart. The issue's two variants are included; a lower
    reference lowers the load pressure, the smaller load orifice after 5 s raises it, and
    more pump and gain bring the piston closer to its stop."""
    c = 'pressure-controlled-pump-simple'
    P, CY, SP = 'Q_Type_Variable_Displacement_Pump', 'C_type_Piston', 'Translational_Spring'
    vals = nominal(c)
    own = {}
    variants = [('own', {}),
                ('D_p x1.4, gain x1.4, V x0.6', {P + '.D_p': 1.4, 'Gain.k': 1.4,
                                                 'Hydraulic_Volume_Multi_Port.V': 0.6}),
                ('pref x0.7, spring x0.6, load x1.5', {'Reference_Pressure.y_A': 0.7,
                                                       SP + '.k': 0.6, 'Disturbance.y_0': 1.5,
                                                       'Disturbance.y_A': 1.5})]
    for label, fac in variants:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        sl = v[CY + '.s_l']
        common(c, label, r, [('Load.P2.p', 0.0, 1e9), ('Laminar_Orifice_1.P1.p', 0.0, 1e9),
                             ('Translational_Mass.P2.x', v['Translational_Mass.x_min'],
                              v['Translational_Mass.x_max']),
                             (CY + '.P3.x', -sl - 1e-3, 1e-3)])
        g = v['Gain.k'] * v[P + '.D_p'] * v[P + '.omega_p'] / (2.0 * math.pi)
        a, cl = v[CY + '.A_1'], v[CY + '.c_leak']
        kc1, kc3 = v['Laminar_Orifice_1.Kc'], v['Laminar_Orifice_3.Kc']
        beta = 1.0 + cl / kc3 + cl / kc1
        for t, pref, kcl in ((0.95, v['Reference_Pressure.y_0'], v['Disturbance.y_0']),
                             (4.9, v['Reference_Pressure.y_0'] + v['Reference_Pressure.y_A'],
                              v['Disturbance.y_0']),
                             (9.9, v['Reference_Pressure.y_0'] + v['Reference_Pressure.y_A'],
                              v['Disturbance.y_0'] + v['Disturbance.y_A'])):
            pl = r.at('Load.P2.p', t)
            p1, p2 = r.at('Laminar_Orifice_3.P1.p', t), r.at('Laminar_Orifice_1.P1.p', t)
            d_hand = (pref - pl) / beta
            check(rel(p1 - p2, d_hand) < 1e-4, '%s %s: at %g s p1 - p2 = %.6g Pa, hand (pref - '
                  'pL)/(1 + c_leak/Kc3 + c_leak/Kc1) = %.6g Pa' % (c, label, t, p1 - p2, d_hand))
            x1 = r.at('Position_Transducer.out', t)
            q_pump, q_hand = g * x1, kcl * (pl - 1e5) - cl * (p1 - p2)
            check(rel(q_pump, q_hand) < 1e-4, '%s %s: at %g s the pump delivers k_g*x1*D*w/2pi '
                  '= %.6g m^3/s, hand load + leak %.6g' % (c, label, t, q_pump, q_hand))
            fs = r.window(SP + '.P2.F', t - 0.5, t)
            fmean = sum(fs) / len(fs)
            check(rel(a * (p1 - p2), fmean) < 5e-3, '%s %s: at %g s the piston force A*(p1 - p2)'
                  ' = %.5g N, the spring %.5g N (mean over 0.5 s)' %
                  (c, label, t, a * (p1 - p2), fmean))
            own.setdefault(label, []).append((pl, x1))
    a0, a1, a2 = own['own'], own[variants[1][0]], own[variants[2][0]]
    check(a2[1][0] < a0[1][0] and a2[2][0] < a0[2][0],
          '%s: a lower reference gives a lower load pressure (%.4g < %.4g, %.4g < %.4g Pa)' %
          (c, a2[1][0], a0[1][0], a2[2][0], a0[2][0]))
    check(a0[2][0] > a0[1][0], '%s: the smaller load orifice after 5 s raises the pressure '
          '(%.6g > %.6g Pa)' % (c, a0[2][0], a0[1][0]))
    check(all(abs(a1[i][1]) < abs(a0[i][1]) for i in range(3)),
          '%s: more pump and gain need less piston travel (%s)' %
          (c, ', '.join('%.3g < %.3g m' % (abs(a1[i][1]), abs(a0[i][1])) for i in range(3))))


def case_line():
    """Hopsan's line test: a flow source (1e-5 m^3/s, 1.1e-5 from t = 0.1 s) into each line,
    whose far end meets a 10 bar source through a near-short orifice; both lines start at
    0 bar. Hand, lossless line (Z_c, delay T): with the far end held at p_s the method of
    characteristics gives p_in(t) = 2*p_s - p_in(t - 2T) + Z_c*(q(t) - q(t - 2T)) for
    t >= 2T, exactly, clamped at 0 by the flow source (the undamped line never settles).
    Hose (length l, diameter d, viscosity eta): it rings at the quarter-wave period 4*l/a,
    a = sqrt(beta_e/rho) (l/a rounded to whole steps, as Hopsan's hose does), and the
    ringing decays at least as fast as steady laminar friction alone gives,
    exp(-16*eta/(rho*d^2)*t); after it the outflow is the inflow."""
    c = 'hydraulic-line-test'
    L, H = 'Lossless_Transmission_Line', 'Long_Line_With_Visco_Elastic_Walls'
    vals = nominal(c)
    per = {}
    for label, fac in [('own', {}), ('Z_c x1.5, deltat x0.6', {L + '.Z_c': 1.5,
                                                               L + '.deltat': 0.6}),
                       ('hose l x1.4, eta x1.5', {H + '.l': 1.4, H + '.eta': 1.5})]:
        r = run(c, scaled(vals, fac), ['--stop', '10', '--samples', '10001'])
        v = values(vals, fac)
        common(c, label, r)
        dt = r.t[1] - r.t[0]
        n2 = int(round(2.0 * v[L + '.deltat'] / dt))
        p, q = r['Pressure_Transducer.out'], r['Step.out']
        ps = v['C_type_Pressure_Source.p']
        # the flow source clamps its pressure at 0 (cavitation), so max(..., 0)
        worst = max(abs(p[i] - max(2.0 * ps - p[i - n2] + v[L + '.Z_c'] *
                                   (q[i - 1] - q[i - 1 - n2]), 0.0))
                    for i in range(n2 + 2, len(p)))
        check(worst < 1.0, '%s %s: lossless line p_in(t) = max(2 p_s - p_in(t - 2T) + Z_c (q(t) '
              '- q(t - 2T)), 0) at every sample (worst %.3g Pa of %.3g)' % (c, label, worst,
                                                                         max(p)))
        ph = r['Pressure_Transducer_1.out']
        a = math.sqrt(v[H + '.beta_e'] / v[H + '.rho'])
        # the hose's wave delay is l/a rounded to whole steps (Hopsan's NT)
        want = 4.0 * math.floor(v[H + '.l'] / a / dt + 0.5) * dt
        ups = [r.t[i] for i in range(1, len(ph)) if ph[i - 1] < ps <= ph[i] and r.t[i] > 1.0]
        period = (ups[-1] - ups[0]) / (len(ups) - 1)
        check(rel(period, want) < 0.03, '%s %s: the hose rings with period %.5g s, hand 4*l/a '
              '= %.5g s' % (c, label, period, want))
        amp = lambda t0: max(abs(x - ps) for x in r.window('Pressure_Transducer_1.out', t0, t0 + 0.5))
        sigma = math.log(amp(2.0) / amp(6.0)) / 4.0
        smin = 16.0 * v[H + '.eta'] / (v[H + '.rho'] * v[H + '.d'] ** 2)
        check(sigma >= smin, '%s %s: the hose ringing decays at %.4g 1/s, at least the laminar '
              '%.4g 1/s' % (c, label, sigma, smin))
        qs = r.window('Flow_Rate_Transducer_1.out', 9.5, 10.0)
        qm = -sum(qs) / len(qs)
        check(rel(qm, 1.1e-5) < 0.03, '%s %s: the hose delivers %.4g m^3/s at the end, the '
              'inflow 1.1e-5' % (c, label, qm))
        per[label] = (period, sigma)
    o, h = per['own'], per['hose l x1.4, eta x1.5']
    check(rel(h[0] / o[0], 1.4) < 0.04 and h[1] > o[1],
          '%s: the longer hose rings 1.4 times slower (%.4f) and more viscous oil damps it '
          'faster (%.3g > %.3g 1/s)' % (c, h[0] / o[0], h[1], o[1]))


def case_43_ls():
    """Hopsan's 4/3 load-sensing valve test: P 100 bar, T 1 bar, A and B volumes joined by a
    laminar orifice (Kc), the spool soft-stepped from -5 to +5 mm over 1..10 s, underlap
    1 um. Hand: the turbulent law of each opened path at every sample (it holds for the node
    pressures the TLM solution gives, volumes or not); the load-sensing port reads pA while
    the spool is on the A side and pB on the B side; at t = 9.9 s (spool 5 mm) the series
    P -> A -> orifice -> B -> T carries q with 99 bar = 2*(q/(K*x))^2 + q/Kc."""
    c = 'hydraulic-43-load-sensing-valve-test'
    V, O = '_4_3_Load_Sensing_Valve', 'Laminar_Orifice'
    vals = nominal(c)
    qs = {}
    for label, fac in [('own', {}), ('Kc x1.4', {O + '.Kc': 1.4}), ('d x0.6', {V + '.d': 0.6})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r)
        valve_law(c, label, r, v, V, '43', 'PABT', ideal=False)
        for t, side in ((1.0, 'B'), (9.9, 'A')):
            pl, pside = r.at(V + '.PL.p', t), r.at(V + '.P%s.p' % side, t)
            check(rel(pl, pside) < 1e-3, '%s %s: at %g s the LS port reads p%s (%.6g, %.6g Pa)'
                  % (c, label, t, side, pl, pside))
        kx_ = kx(v, V, 'f_pa', 5e-3 - v[V + '.x_pa'])
        kc = v[O + '.Kc']
        lo, hi = 0.0, 1.0
        for _ in range(200):
            q = 0.5 * (lo + hi)
            lo, hi = (q, hi) if 2.0 * (q / kx_) ** 2 + q / kc < 99e5 else (lo, q)
        got = r.at(V + '.PA.q', 9.9)
        check(rel(got, lo) < 1e-3, '%s %s: series flow at 9.9 s %.6g m^3/s, hand %.6g' %
              (c, label, got, lo))
        qs[label] = got
    check(qs['Kc x1.4'] > qs['own'] > qs['d x0.6'], '%s: a larger orifice passes more, a '
          'smaller spool less (%.4g > %.4g > %.4g)' % (c, qs['Kc x1.4'], qs['own'], qs['d x0.6']))


def slope(r, name, t0, t1):
    """Least-squares slope of a logged variable over [t0, t1]."""
    pts = [(t, x) for t, x in zip(r.t, r[name]) if t0 <= t <= t1]
    n = len(pts)
    mt = sum(t for t, _ in pts) / n
    mx = sum(x for _, x in pts) / n
    return sum((t - mt) * (x - mx) for t, x in pts) / sum((t - mt) ** 2 for t, _ in pts)


def case_cylinder_q():
    """Hopsan's Q-type cylinder test. Three 1000 kg pistons (a C-type cylinder with a mass, a
    Q-type cylinder, a Q-type piston with mass load) are driven by 100 bar (the constant) on
    A1 and 90 bar on A2, against F = 100 N: hand, they accelerate at
    a = ((p1 - p2)*A - F)/m until the stop. Three others are held by zero flow: the Q-type
    cylinder between two 0.2 L volumes only compresses the oil, within 2*F/k_oil of its start
    (k_oil = beta*A^2*(1/V1 + 1/V2), the undamped swing about the static deflection).
    The TLM volumes and chambers add a small parasitic inertance, so the accelerations agree
    with the hand value within 3 %."""
    c = 'hydraulic-cylinder-q-test'
    vals = nominal(c)
    acc = {}
    driven = [('Velocity_Transducer_1.out', 'Force_Transformer_3', 'Translational_Mass_1.m'),
              ('Velocity_Transducer.out', 'Force_Transformer_4', 'Q_type_Cylinder_1.m_l'),
              ('Velocity_Transducer_5.out', 'Force_Transformer_5', 'HydraulicPistonMload_2.mL')]
    for label, fac in [('own', {}), ('p1 x1.05', {'Constant.y': 1.05}),
                       ('F x1.5', {'Force_Transformer_3.F': 1.5, 'Force_Transformer_4.F': 1.5,
                                   'Force_Transformer_5.F': 1.5})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r)
        for sensor, force, mass in driven:
            a_hand = ((v['Constant.y'] - 9e6) * 1e-3 - v[force + '.F']) / v[mass]
            a = abs(slope(r, sensor, 0.1, 0.35))
            check(rel(a, a_hand) < 0.03, '%s %s: %s accelerates at %.5g m/s^2, hand %.5g' %
                  (c, label, sensor, a, a_hand))
            acc[(label, sensor)] = a
        k_oil = 1e9 * 1e-6 * (1.0 / 2e-4 + 1.0 / 2e-4)
        check(all(0.0 <= x <= 0.4 for x in r['Position_Transducer_1.out']),
              '%s %s: the held piston with mass load stays within its stroke' % (c, label))
        for pos in ('Position_Transducer',):
            x = r[pos + '.out']
            dev = max(abs(xx - x[0]) for xx in x)
            check(dev <= 2.0 * 100.0 / k_oil * 1.05, '%s %s: %s held by the oil within %.3g m '
                  '(2*F/k_oil = %.3g m)' % (c, label, pos, dev, 2.0 * 100.0 / k_oil))
    for sensor, _, _ in driven:
        o = acc[('own', sensor)]
        check(acc[('p1 x1.05', sensor)] > o > acc[('F x1.5', sensor)],
              '%s: %s more pressure accelerates faster, more load slower (%.4g > %.4g > %.4g)'
              % (c, sensor, acc[('p1 x1.05', sensor)], o, acc[('F x1.5', sensor)]))


def case_cylinder_q2():
    """Hopsan's Q-type cylinder test 2: a 4/3 valve (P 100 bar, T 1 bar) driven by a 1 Hz
    sine of 0.5 mm moves a nearly massless Q-type piston (A1 = 1.5 A2) with no load. Hand,
    quasi-static with the logged spool position x: the piston balances A1*pA = A2*pB, the
    meter-in and meter-out edges pass A1*v and A2*v, so for x > 0 (P -> A, B -> T)
    v = K*x'*sqrt((pP - pT/r)/(A1^2 + A2^2/r)) and for x < 0
    v = -K*x'*sqrt((pP - r*pT)/(A2^2 + r*A1^2)), r = A1/A2, x' the opening with the 1 um
    underlap. Away from the reversals (|x| > 0.2 mm) and the ends of the 1 m stroke, which
    the piston reaches in every half period: the median within 3 % and 90 % of the samples
    within 6 % (at 8 m/s the two 0.1 L volumes' compressibility and the TLM's parasitic
    inertance cost 1-2 %, the worst samples follow a start from a stop); a larger spool stroke and a higher
    supply both speed the piston up."""
    c = 'hydraulic-cylinder-q-test-2'
    V, Q = '_4_3_Directional_Valve', 'Q_type_Piston'
    vals = nominal(c)
    peak = {}
    for label, fac in [('own', {}), ('sine x1.4', {'Sine_Wave.y_A': 1.4}),
                       ('supply x0.6', {'C_type_Pressure_Source.p': 0.6})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r, [('Position_Transducer.out', 0.0, v[Q + '.s_l'])])
        a1, a2 = v[Q + '.A_1'], v[Q + '.A_2']
        rr = a1 / a2
        pp, pt = v['C_type_Pressure_Source.p'], v['C_type_Tank.p']
        kv = edge_k(v, V, 'f_pa')
        errs = []
        for i in range(1, len(r.t)):
            x = r[V + '.xv'][i - 1]  # the velocity sensor reports the previous step
            pos = r['Position_Transducer.out'][i]
            if abs(x) < 2e-4 or r.t[i] < 0.5 or not 1e-3 < pos < v[Q + '.s_l'] - 1e-3:
                continue  # near a reversal, or at an end of the stroke
            if x > 0:
                want = kv * (x - v[V + '.x_pa']) * math.sqrt((pp - pt / rr) / (a1 ** 2 + a2 ** 2 / rr))
            else:
                want = -kv * (-x - v[V + '.x_pb']) * math.sqrt((pp - rr * pt) / (a2 ** 2 + rr * a1 ** 2))
            got = r['Velocity_Transducer.out'][i]
            errs.append(abs(got - want) / abs(want))
        errs.sort()
        n = len(errs)
        check(n > 300 and errs[n // 2] < 0.03 and errs[int(0.9 * n)] < 0.06,
              '%s %s: piston velocity the quasi-static meter-in/out law at %d samples: median '
              'error %.3g, 90 %% within %.3g (the rest just after the piston leaves a stop, '
              'where it accelerates)' % (c, label, n, errs[n // 2], errs[int(0.9 * n)]))
        peak[label] = max(abs(x) for x in r['Velocity_Transducer.out'])
    check(peak['sine x1.4'] > peak['own'] > peak['supply x0.6'],
          '%s: peak speed %.4g (stroke x1.4) > %.4g > %.4g m/s (supply x0.6)' %
          (c, peak['sine x1.4'], peak['own'], peak['supply x0.6']))


def case_sub_system():
    """Hopsan's sub-system example: two position servos (proportional gains PGain, 4/3 valves
    with 0.1 mm positive overlap, 28 bar supply) follow a pulse 0.2 -> 0.4 m (3..4 s) under a
    load force. Hand: at rest the spool stays inside its overlap, so the position error is at
    most x_pa/PGain (the overlap dead band; the servo that the load pushes into it sits at
    its edge, still creeping into it by 0.3 % at 3.9 s); a larger gain narrows the band, a
    larger load does not widen it."""
    c = 'sub-system-example'
    vals = nominal(c)
    for label, fac in [('own', {}), ('PGain x1.4', {'Servo1.PGain': 1.4, 'Servo2.PGain': 1.4}),
                       ('Force x1.5', {'Force': 1.5})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r, [('Servo1_Position.out', 0.0, 1.0), ('Servo2_Position.out', 0.0, 1.0)])
        for s_ in ('Servo1', 'Servo2'):
            band = v[s_ + '._4_3_Servo_Valve.x_pa'] / v[s_ + '.PGain']
            for t, ref in ((2.9, 0.2), (3.9, 0.4), (9.9, 0.2)):
                e = abs(r.at(s_ + '_Position.out', t) - ref)
                check(e <= band * 1.01, '%s %s: %s at %g s is %.4g m from %g, within the dead '
                      'band x_pa/PGain = %.4g m' % (c, label, s_, t, e, ref, band))


def case_position_servo():
    """Hopsan's position servo: PI control (GainP, GainI with an integrator) of a 100 kg mass
    on a spring through a 4/3 valve with 0.1 mm overlap, supplied by a fixed pump and a
    200 bar relief valve; the reference steps 0.2 -> 0.7 m at t = 1 s. Hand: at rest the
    whole pump flow q passes the relief valve, which then sits on its static characteristic
    q = x*sqrt(dp), x = (p - p_max)/(Cs + Cf*dp): the mean supply pressure of the last 0.5 s
    is p_max + q*(Cs + Cf*dp)/sqrt(dp) within 1 %; the position settles (its mean, the servo
    hunts) within 1 cm of the reference; the saturated valve makes the rise flow-limited, so
    a smaller step is there sooner."""
    c = 'position-servo'
    RV, PU = 'Pressure_Relief_Valve', 'Q_type_Fixed_Displacement_Pump_1'
    vals = nominal(c)
    rise = {}
    for label, fac in [('own', {}), ('GainP x1.4', {'GainP.k': 1.4}),
                       ('step x0.6', {'Step.y_A': 0.6})]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r, [('Position_Sensor.out', 0.0, 1.0)])
        q = v[PU + '.D_p'] * v[PU + '.n_p'] / (2.0 * math.pi)
        pn = 7e6
        cs, cf = math.sqrt(pn) / v[RV + '.k_cs'], 1.0 / (v[RV + '.k_cf'] * math.sqrt(pn))
        dp = v[RV + '.p_max']
        pcap = v[RV + '.p_max'] + q * (cs + cf * dp) / math.sqrt(dp)
        pw = r.window(RV + '.P1.p', 2.5, 3.0)
        pm = sum(pw) / len(pw)
        check(rel(pm, pcap) < 0.01, '%s %s: supply pressure at rest %.5g Pa, the relief valve '
              'passing the pump flow %.5g Pa' % (c, label, pm, pcap))
        ref = v['Step.y_0'] + v['Step.y_A']
        tail = r.window('Position_Sensor.out', 2.5, 3.0)
        mean = sum(tail) / len(tail)
        check(abs(mean - ref) < 0.01, '%s %s: position settles at %.5g m (mean of the last 0.5 s),'
              ' reference %g m' % (c, label, mean, ref))
        x = r['Position_Sensor.out']
        k90 = next(i for i in range(len(x)) if r.t[i] > 1.0 and
                   abs(x[i] - v['Step.y_0']) >= 0.9 * abs(ref - v['Step.y_0']))
        rise[label] = r.t[k90] - 1.0
    check(rise['step x0.6'] < rise['own'], '%s: the flow-limited servo covers 90 %% of a smaller '
          'step sooner (%.4g < %.4g s)' % (c, rise['step x0.6'], rise['own']))


def case_dynamic_pressure_feedback():
    """Hopsan's dynamic pressure feedback: a position servo (zero-overlap 4/3 valve, 200 bar)
    with high-pass filtered pressure feedback moves a 50 kg mass on a spring, against 200 N,
    after a 1 Hz square reference between 0.4 and 0.6 m. Hand: a zero-overlap valve has no
    dead band, so the position reaches the reference: within 1 mm at the end of every half
    period; the mass stays within its limits [0, 1]."""
    c = 'dynamic-pressure-feedback'
    vals = nominal(c)
    for label, fac in [('own', {}), ('gain x1.4', {'Gain_1.k': 1.4}),
                       ('mass x1.5', {'Translational_Mass.m': 1.5})]:
        r = run(c, scaled(vals, fac))
        common(c, label, r, [('Position_Sensor.out', 0.0, 1.0)])
        worst = max(abs(r.at('Position_Sensor.out', t) - r.at('Square_Wave.out', t))
                    for t in (0.45, 0.95, 1.45, 1.95, 2.45, 2.95))
        check(worst < 1e-3, '%s %s: at the end of each half period the position is within '
              '%.3g m of the reference' % (c, label, worst))


def case_load_sensing():
    """Hopsan's load-sensing system: a pressure-controlled pump (margin p_dif over the highest
    load pressure, picked by shuttle valves) and a 200 bar relief valve supply four cylinders
    through 4/3 load-sensing valves, each lifting F = 1 kN, driven by pulse trains. Hand: the
    pressure stays below the relief setting, the cylinders within their 1 m stroke, and on
    average the pump holds the margin less the regulator's droop,
    mean(p2 - pLS) = p_dif - r_p*mean(q), within 10 %; a larger margin or a heavier load
    raises the mean pump pressure."""
    c = 'load-sensing-system'
    P = 'Variable_Pump_With_Pressure_Control'
    vals = nominal(c)
    mean_p = {}
    forces = ['Force_Transformer', 'Force_Transformer_1', 'Force_Transformer_2',
              'Force_Transformer_3']
    for label, fac in [('own', {}), ('p_dif x1.4', {P + '.p_dif': 1.4}),
                       ('F x1.5', dict((f + '.F', 1.5) for f in forces))]:
        r = run(c, scaled(vals, fac))
        v = values(vals, fac)
        common(c, label, r, [(P + '.P2.p', 0.0, v['Pressure_Relief_Valve.p_max'])] +
               [('Position_Sensor%s.out' % n, 0.0, 1.0) for n in ('', '_1', '_2', '_3')])
        p2, pls, q = r[P + '.P2.p'], r[P + '.PREF.p'], r[P + '.P2.q']
        margin = sum(a - b for a, b in zip(p2, pls)) / len(p2)
        want = v[P + '.p_dif'] - v[P + '.r_p'] * sum(q) / len(q)
        check(rel(margin, want) < 0.1, '%s %s: mean margin p2 - pLS = %.5g Pa, hand p_dif - '
              'r_p*mean(q) = %.5g Pa' % (c, label, margin, want))
        mean_p[label] = sum(p2) / len(p2)
    check(mean_p['p_dif x1.4'] > mean_p['own'] and mean_p['F x1.5'] > mean_p['own'],
          '%s: mean pump pressure %.5g (margin x1.4), %.5g (load x1.5) > %.5g Pa' %
          (c, mean_p['p_dif x1.4'], mean_p['F x1.5'], mean_p['own']))


CASE_FUNCS = {
    'sub-system-example': case_sub_system,
    'position-servo': case_position_servo,
    'dynamic-pressure-feedback': case_dynamic_pressure_feedback,
    'load-sensing-system': case_load_sensing,
    'hydraulic-cylinder-q-test-2': case_cylinder_q2,
    'hydraulic-cylinder-q-test': case_cylinder_q,
    'hydraulic-43-load-sensing-valve-test': case_43_ls,
    'hydraulic-line-test': case_line,
    'pressure-controlled-pump-simple': case_pc_pump_simple,
    'variable-pump-with-pressure-control': case_ls_pump,
    'pressure-relief-valve-characteristics': case_relief,
    'hydraulic-pilot-controlled-check-valve': case_pilot_check,
    'hydraulic-ackumulator-test': case_accumulator,
    'hydraulic-fixed-displacement-pump-test': case_fixed_pump,
    'hydraulic-variable-displacement-pump-test': case_variable_pump,
    'bouncing-ball': case_bouncing_ball,
    'hydraulic-22-on-off-valve-test': case_22_on_off,
    'hydraulic-22-valve-test': case_22_valve,
    'hydraulic-32-on-off-valve-test': case_32_on_off,
    'hydraulic-42-on-off-valve-test': case_42_on_off,
    'hydraulic-43-valve-test': case_43_valve,
}


def main(argv):
    global HOPLITE, CASES
    HOPLITE, CASES = argv[1], argv[2]
    names = argv[3:] or sorted(CASE_FUNCS)
    for n in names:
        if n not in CASE_FUNCS:
            print('FAIL  unknown case %r' % n)
            return 1
        CASE_FUNCS[n]()
    bad = RESULTS.count(False)
    print('%d checks, %d failed' % (len(RESULTS), bad))
    return 1 if bad or not RESULTS else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
