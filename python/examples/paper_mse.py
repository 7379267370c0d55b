"""The paper's MSE figure from Python: the formation error of its three runs against time.

    PYTHONPATH=build/python python3 python/examples/paper_mse.py scenarios/paper.json mse.png

Prints one line per run (slug, MSE at t_0 and t_K, decay rate, Theorem 1's status), and last a JSON
object {slug: final MSE} (what the test suite compares with `otaform sim`).
"""

import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import otaform  # noqa: E402


def main(scenario_file: str, figure: str) -> None:
    scenario = otaform.load(scenario_file)
    fig, ax = plt.subplots(figsize=(7, 4))
    finals = {}
    for k, info in enumerate(scenario.runs):
        run = otaform.simulate(scenario, k)
        theory = run.analyze()
        ax.semilogy(run.t, run.mse, label=info["label"])
        finals[run.slug] = run.summary["mse_final"]
        print(f"{run.slug}: MSE {run.mse[0]:.3g} -> {run.mse[-1]:.3g}, decay rate "
              f"{run.summary['decay_rate']:.3g} 1/s, Theorem 1 "
              f"{theory['theorem1']['status']}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("formation MSE [m²]")
    ax.set_title(f"{scenario.name}: the formation error of each run")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(figure, dpi=120)
    print(json.dumps(finals))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: paper_mse.py SCENARIO.json FIGURE.png")
    main(sys.argv[1], sys.argv[2])
