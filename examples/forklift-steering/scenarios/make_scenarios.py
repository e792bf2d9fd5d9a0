#!/usr/bin/python3
"""Write the forklift example's scenario traces (CSV) next to this script.

Columns (time in s, the rest played by signal.table blocks of model.xml):
  y3, y4   coil signals of the steering valve, normalised current 0..1 (1 = maximum); Y3
           steers right, Y4 left (thesis section 5.1). They are dead-band compensated: a
           non-zero request starts just above the dead band db = 0.1 of the model.
  y7       accumulator on/off valve Y7, 1 = open;  y31  return-side on/off valve Y31
  fn       the other function sharing the pump (section 1.2.2, the speeds of section
           4.2.3): 0 none, 1 horizontal fork motion (1050 rpm), 2 fork rotation fast
           (870 rpm), 3 fork rotation slow (500 rpm), 4 horizontal + rotation (1560 rpm),
           5 initial lift (1870 rpm); while one is on, the pump runs at its speed into its
           circuit
  p_fn     pressure of that function's circuit, Pa (the disturbance of section 3.1)
  fric     friction factor of the articulation: 2 standing still (the tyres scrub; test 1
           "the static friction is detected"), 1 in slow free manoeuvring, 0.5 rolling along
           the wire at medium speed (thesis section 6: the two driving cases differ only in
           the mechanics)
Scenarios (thesis Appendix 2, test plans):
  test1   stationary steering, full right then full left and back, with accumulator reloads
  test4   slow forward drive, free manoeuvring with large steering changes
  test6   wire guidance: small fast corrections with the "wake-up" peak and the push-back by
          the opposite coil (section 5.1.2), and a straight stretch with zero signal at the
          end (section 5.1.3)
  test7   wire guidance in closed loop (model.xml's wire = 1: the guidance controller makes
          Y3 and Y4, whose columns here are 0) with an empty initial lift after 9 s (9-12 s,
          test 7), 40 s
  functions  standing, no steering: each other function in turn for 1.5 s (section 4.2.3)
  test11  maximum steering signal, first right then left (section 7.2.4)
  speed   one constant signal (0.5) from straight ahead, for the compensator study (7.1.2)
  valve_char  standing, slow ramps of Y3 0 -> 1 -> 0 and then of Y4 (2 s up, 2 s down): the
          valve's characteristic, spool position against signal, with its hysteresis
Usage: python3 make_scenarios.py   (deterministic: the wire-guidance corrections come from a
seeded generator, so the files are the same on every run)
"""
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
COLS = ["time", "y3", "y4", "y7", "y31", "fn", "p_fn", "fric"]
LIFT = 5  # fn code of the initial lift
P_ATM = 1e5


def write(name, rows, doc):
    with open(os.path.join(HERE, name + ".csv"), "w") as f:
        f.write(f"# {doc}\n# written by make_scenarios.py\n")
        f.write(",".join(COLS) + "\n")
        for r in rows:
            f.write(",".join(f"{v:.6g}" for v in r) + "\n")


def steps(segments, fric, t_end, lift=None):
    """segments: (t_start, t_end, y3, y4); piecewise constant with 1 ms edges."""
    rows = [(0.0, 0, 0, 1, 1, 0, P_ATM, fric)]
    for t0, t1, y3, y4 in segments:
        rows.append((t0, 0, 0, 1, 1, 0, P_ATM, fric))
        rows.append((t0 + 1e-3, y3, y4, 1, 1, 0, P_ATM, fric))
        rows.append((t1, y3, y4, 1, 1, 0, P_ATM, fric))
        rows.append((t1 + 1e-3, 0, 0, 1, 1, 0, P_ATM, fric))
    rows.append((t_end, 0, 0, 1, 1, 0, P_ATM, fric))
    return rows


def test1():
    s = 0.8
    seg = [(0.5, 3.0, s, 0), (4.0, 8.0, 0, s), (9.0, 13.0, s, 0), (14.0, 18.0, 0, s),
           (19.0, 23.0, s, 0), (24.0, 28.0, 0, s), (29.0, 33.0, s, 0)]
    write("test1", steps(seg, 2.0, 34.0), "test 1: stationary steering, full right/left, reloads")


def test4():
    """Free manoeuvring: smooth steering requests of changing size and direction."""
    rows, dt = [], 0.02
    n = int(24.0 / dt)
    for k in range(n + 1):
        t = k * dt
        a = 0.75 + 0.2 * math.sin(2 * math.pi * t / 17.0)  # changing request size
        u = a * math.sin(2 * math.pi * t / 7.0) if t > 0.5 else 0.0
        y3, y4 = (u, 0.0) if u > 0 else (0.0, -u)
        # dead-band compensation: a request jumps over the dead band (db = 0.1)
        y3 = 0.1 + y3 if y3 > 0.02 else 0.0
        y4 = 0.1 + y4 if y4 > 0.02 else 0.0
        rows.append((t, y3, y4, 1, 1, 0, P_ATM, 1.0))
    write("test4", rows, "test 4: slow drive, free manoeuvring, large steering")


def wire_guidance(name, doc):
    """Wire guidance: corrections of 0.1-0.25 s with wake-up peak and push-back."""
    rng = random.Random(6)
    fric = 0.5
    events = []  # (time, y3, y4)
    t, side = 1.0, 1
    while t < 31.0:
        plateau = rng.uniform(0.11, 0.13)
        length = rng.uniform(0.06, 0.16)
        wake, push = 0.35, 0.3   # wake = u_wake of model.xml
        main, back = (1, 2) if side > 0 else (2, 1)  # steering coil, push-back coil
        for dt_, m, b in ((0.0, 0, 0), (0.001, wake, 0), (0.04, wake, 0), (0.041, plateau, 0),
                          (0.04 + length, plateau, 0), (0.041 + length, 0, push),
                          (0.08 + length, 0, push), (0.081 + length, 0, 0)):
            v = [t + dt_, 0.0, 0.0]
            v[main] += m
            v[back] += b
            events.append(tuple(v))
        t += rng.uniform(1.0, 2.2)
        side = -side
    times = sorted({e[0] for e in events} | {0.0, 40.0})
    rows = []
    for tt in times:
        y3 = y4 = 0.0
        for e in events:
            if e[0] <= tt:
                y3, y4 = e[1], e[2]
        rows.append((tt, y3, y4, 1, 1, 0, P_ATM, fric))
    write(name, rows, doc)


def test6():
    wire_guidance("test6", "test 6: wire guidance, small fast corrections, zero signal "
                  "from 31.5 s")


def test7():
    """Initial lift (test 7: forks lifted after 9 s, empty): pump at lift speed, 60 bar; the
    coil signals come from the closed loop, so their columns are 0; rolling along the wire."""
    rows = [(0.0, 0, 0, 1, 1, 0, P_ATM, 0.5), (9.0, 0, 0, 1, 1, 0, P_ATM, 0.5),
            (9.001, 0, 0, 1, 1, LIFT, 60e5, 0.5), (12.0, 0, 0, 1, 1, LIFT, 60e5, 0.5),
            (12.001, 0, 0, 1, 1, 0, P_ATM, 0.5), (40.0, 0, 0, 1, 1, 0, P_ATM, 0.5)]
    write("test7", rows, "test 7: wire guidance in closed loop (wire = 1), an empty initial "
          "lift at 9-12 s")


def functions():
    """Each other function for 1.5 s, standing, no steering; its circuit at 60 bar."""
    rows = [(0.0, 0, 0, 1, 1, 0, P_ATM, 2.0)]
    for k in range(1, 6):
        t0 = 1.0 + 2.0 * (k - 1)
        rows += [(t0, 0, 0, 1, 1, 0, P_ATM, 2.0), (t0 + 1e-3, 0, 0, 1, 1, k, 60e5, 2.0),
                 (t0 + 1.5, 0, 0, 1, 1, k, 60e5, 2.0), (t0 + 1.501, 0, 0, 1, 1, 0, P_ATM, 2.0)]
    rows.append((11.0, 0, 0, 1, 1, 0, P_ATM, 2.0))
    write("functions", rows, "the other functions of the pump, each for 1.5 s (4.2.3)")


def test11():
    seg = [(0.5, 3.0, 1.0, 0), (3.5, 7.5, 0, 1.0)]
    write("test11", steps(seg, 2.0, 8.0), "test 11: maximum steering signal, right then left")


def speed():
    write("speed", steps([(0.2, 2.2, 0.5, 0)], 1.0, 2.5), "constant signal 0.5 from straight ahead")


def valve_char():
    """Ramps slow against the spool (2 s for the signal range, t_rise 0.2 s for the stroke)."""
    rows = [(0.0, 0, 0, 1, 1, 0, P_ATM, 2.0), (0.5, 0, 0, 1, 1, 0, P_ATM, 2.0),
            (2.5, 1, 0, 1, 1, 0, P_ATM, 2.0), (4.5, 0, 0, 1, 1, 0, P_ATM, 2.0),
            (5.5, 0, 0, 1, 1, 0, P_ATM, 2.0), (7.5, 0, 1, 1, 1, 0, P_ATM, 2.0),
            (9.5, 0, 0, 1, 1, 0, P_ATM, 2.0), (10.0, 0, 0, 1, 1, 0, P_ATM, 2.0)]
    write("valve_char", rows, "slow ramps of Y3 and Y4 (the valve characteristic)")


if __name__ == "__main__":
    test1()
    test4()
    test6()
    test7()
    test11()
    functions()
    speed()
    valve_char()
