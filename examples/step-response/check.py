#!/usr/bin/python3
"""Compare the step-response run with the analytic first-order response.

p(t) = p0 + (ps - p0) * (1 - exp(-(t - t_step) / tau)),  tau = V / (beta_e * Kc)
with the parameters read from the results file itself (so a --set changes both sides).
Exits 1 if the largest deviation after the step exceeds 1 % of the step height.
"""
import json
import math
import sys

res = json.load(open(sys.argv[1]))
par = {k: v["value"] for k, v in res["parameters"].items() if "value" in v}
V, beta, kc = par["chamber.V"], par["chamber.beta_e"], par["orifice.Kc"]
p0, step, t_step = par["command.y_0"], par["command.y_A"], par["command.t_step"]
tau = V / (beta * kc)
t = res["time"]
p = res["variables"]["gauge.out"]["values"]
worst, worst_t = 0.0, 0.0
for ti, pi in zip(t, p):
    pa = p0 if ti < t_step else p0 + step * (1 - math.exp(-(ti - t_step) / tau))
    err = abs(pi - pa) / step
    if err > worst:
        worst, worst_t = err, ti
print(f"tau = {tau:.4g} s; final pressure {p[-1] / 1e5:.4f} bar "
      f"(analytic {(p0 + step * (1 - math.exp(-(t[-1] - t_step) / tau))) / 1e5:.4f} bar); "
      f"largest deviation {100 * worst:.3f} % of the step at t = {worst_t:.4f} s")
sys.exit(0 if worst <= 0.01 else 1)
