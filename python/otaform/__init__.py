"""otaform from Python: scenarios, the simulator, the paper's theory and sweeps, in process.

    import otaform
    s = otaform.load("scenarios/paper.json")        # ValueError naming the field when invalid
    r = otaform.simulate(s, "run1-mu0-T0.1")         # one run: numpy arrays
    r.positions.shape                                # (K + 1, n, 2): p_i,k at t_0..t_K
    r.H(0)                                           # H_0 as a scipy.sparse CSR matrix
    r.analyze()["theorem1"]                          # what otaform analyze writes in summary.json
    for point in otaform.sweep("scenarios/sweep-mu-T.json"):
        print(point["values"], point["decay_rate"])

The same C++ objects as `otaform sim`, `analyze` and `sweep` (the GIL is released while they
run); simulate(..., out=DIR) writes DIR/<slug>/ byte for byte as `otaform sim` does.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from typing import Iterator, Optional, Union

from . import _otaform

__all__ = ["Scenario", "Run", "load", "load_sweep", "simulate", "sweep"]

Scenario = _otaform.Scenario
PathLike = Union[str, "os.PathLike[str]"]


def load(scenario: Union[PathLike, dict], seed: Optional[int] = None,
         base_dir: Optional[PathLike] = None) -> Scenario:
    """A scenario from a file or from a dict (the file's JSON), validated and resolved.

    Trace files are found relative to the file (a dict: base_dir, default the working folder).
    `seed` replaces the scenario's and every run's seed (otaform sim --seed). Raises ValueError
    with the message otaform prints ("invalid scenario: <field> = <value>, expected ...").
    """
    if isinstance(scenario, dict):
        return _otaform.parse_scenario(json.dumps(scenario), os.fspath(base_dir or "."), seed)
    return _otaform.load_scenario(os.fspath(scenario), seed)


class Run:
    """One simulated run: its arrays (K rounds, n agents) and what summary.json says of it.

    t [K + 1]; positions [K + 1, n, 2] and headings [K + 1, n] at t_0..t_K; references [K, n, 2]
    (r_i,k+, held over (t_k, t_k+1]); held [K, n]; mse and disagreement [K + 1];
    ota_transmissions, node_to_node_transmissions, active_links [K]; the realised H_k as COO
    arrays weights_round, weights_row, weights_col, weights_value (H(k) builds one matrix).
    """

    def __init__(self, recording: "_otaform.Recording"):
        self._recording = recording
        self.slug: str = recording.slug
        for name, value in recording.arrays().items():
            setattr(self, name, value)
        self.summary: dict = recording.summary()

    @property
    def rounds(self) -> int:
        return len(self.ota_transmissions)

    @property
    def agents(self) -> int:
        return self.positions.shape[1]

    def H(self, k: int):
        """H_k as a scipy.sparse CSR matrix (n x n, rows summing to 1)."""
        from scipy import sparse

        if not 0 <= k < self.rounds:
            raise IndexError(f"round {k}: expected 0 <= k < {self.rounds}")
        at = self.weights_round == k
        n = self.agents
        return sparse.csr_matrix((self.weights_value[at], (self.weights_row[at],
                                                           self.weights_col[at])), shape=(n, n))

    def analyze(self, max_window: int = 10, sigma_grid: int = 400) -> dict:
        """The run's theory (Theorems 1 and 2, the mixing curve, tracking constants), as
        `otaform analyze` writes it in summary.json's "theory"."""
        return self._recording.analyze(max_window, sigma_grid)

    def __repr__(self) -> str:
        return (f"<otaform.Run '{self.slug}': {self.agents} agents, {self.rounds} rounds, "
                f"MSE {self.mse[0]:.3g} -> {self.mse[-1]:.3g}>")


def simulate(scenario: Union[Scenario, PathLike, dict], run: Union[int, str] = 0,
             out: Optional[PathLike] = None, seed: Optional[int] = None) -> Run:
    """Simulates one run of the scenario (its index or slug), as `otaform sim` does.

    With `out`, the run's files (out/<slug>/agents.csv, rounds.csv, weights.csv) are written
    too, byte for byte what `otaform sim --out out` writes there.
    """
    if not isinstance(scenario, Scenario):
        scenario = load(scenario, seed=seed)
    elif seed is not None:
        raise ValueError("seed: give it to load() (the scenario is resolved with its seed)")
    return Run(_otaform.simulate(scenario, run, None if out is None else os.fspath(out)))


def sweep(file: PathLike, scratch: Optional[PathLike] = None) -> Iterator[dict]:
    """Yields the points of a sweep file (otaform sweep), one dict each as it is run:
    {"point", "values" (axis path -> value), "seed", "outcome", "decay_rate", "mse_final",
    "mse_floor", "mse_floor_predicted", "T_min", "theorem1_T_star", "theorem1" (bool),
    "theorem2_min_margin", "theorem2" (bool), "wall_ms", "error"}: the columns of sweep.csv,
    the same numbers (axis values keyed by their paths). Each point runs in a scratch
    folder (under `scratch`, else a temporary one) that is removed afterwards.
    """
    spec = _otaform.load_sweep(os.fspath(file))
    own = scratch is None
    root = tempfile.mkdtemp(prefix="otaform-sweep-") if own else os.fspath(scratch)
    try:
        for i in range(len(spec)):
            yield _otaform.run_sweep_point(spec, i, os.path.join(root, f"point-{i}"))
    finally:
        if own:
            shutil.rmtree(root, ignore_errors=True)


def load_sweep(file: PathLike) -> "_otaform.SweepSpec":
    """A sweep file, validated (its name, metric, axes, seeds; len() is its number of points)."""
    return _otaform.load_sweep(os.fspath(file))

