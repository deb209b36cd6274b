"""The dissertation's single-disk rotor from Python: Campbell diagram, threshold speed, and a
Monte Carlo of the threshold over the fit's uncertain moment damping.

Run from the repository root after `pip install ".[plot]"`:

    python examples/python/threshold_study.py [OUT_DIR]

It writes campbell.png and threshold_histogram.png to OUT_DIR (default: the current folder) and
prints the threshold's percentiles and the probability of instability below 10 000 rpm.
"""

import os
import sys

import numpy as np

import whirl


class LogUniform:
    """log-uniform between lo and hi, with scipy.stats' rvs interface (scipy not needed)."""

    def __init__(self, lo, hi):
        self.lo, self.hi = np.log(lo), np.log(hi)

    def rvs(self, size, random_state):
        return np.exp(random_state.uniform(self.lo, self.hi, size))


def main(out):
    import matplotlib

    matplotlib.use("Agg")
    here = os.path.dirname(os.path.abspath(__file__))
    model = whirl.load(os.path.join(here, "..", "jafri", "single_disk_tight.toml"))

    c = model.campbell(np.arange(0.0, 15001.0, 250.0), modes=6)
    c.plot().savefig(os.path.join(out, "campbell.png"), dpi=100)
    fwd = [cs["speed_rpm"] for cs in c.critical_speeds if cs["whirl"] == "forward"]
    print(f"first forward critical speed: {min(fwd):.0f} rpm" if fwd else "no forward critical speed below 15000 rpm")

    # the interface's moment damping (lbf·in·s/rad, the model file's units) from a tenth to ten
    # times the dissertation's Table 2 value
    mc = whirl.monte_carlo(model, {"interface.0.moment_damping": LogUniform(2.1486e2, 2.1486e5)}, 32,
                           range=(0.0, 15000.0), step=250.0, seed=2007)
    p5, p50, p95 = mc.percentiles([5, 50, 95])
    print(f"threshold over {mc.n} samples: 5 % {p5:.0f}, median {p50:.0f}, 95 % {p95:.0f} rpm (inf: stable to 15000 rpm)")
    print(f"probability of instability below 10000 rpm: {mc.probability_unstable_below(10000.0):.2f}")

    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    t = mc.threshold_rpm
    ax.hist(t[np.isfinite(t)], bins=12)
    ax.set_xlabel("threshold speed (rpm)")
    ax.set_ylabel("samples")
    ax.set_title(f"single-disk rotor, tight fit: {np.isnan(t).sum()} of {mc.n} samples stable to 15000 rpm")
    fig.savefig(os.path.join(out, "threshold_histogram.png"), dpi=100)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
