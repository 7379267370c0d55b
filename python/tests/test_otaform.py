"""`import otaform` against the command line: the same scenario errors, the same files byte for
byte, arrays equal to agents.csv and rounds.csv, the theory `otaform analyze` writes, the points
of `otaform sweep`, the GIL released while C++ runs, and the example script.

Run by ctest (test "python"), which sets PYTHONPATH to build/python, OTAFORM_BIN to build/bin
and OTAFORM_SOURCE to the checkout.
"""

import csv
import json
import math
import os
import pathlib
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import otaform

SOURCE = pathlib.Path(os.environ.get("OTAFORM_SOURCE", pathlib.Path(__file__).parents[2]))
BIN = pathlib.Path(os.environ.get("OTAFORM_BIN", SOURCE / "build" / "bin"))
PAPER = SOURCE / "scenarios" / "paper.json"
RADIO = SOURCE / "scenarios" / "radio.json"


def otaform_cli(*args, check=True):
    done = subprocess.run([str(BIN / "otaform"), *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"otaform {' '.join(map(str, args))}: exit {done.returncode}\n"
                             f"{done.stderr}")
    return done


@pytest.fixture(scope="module")
def paper_cli(tmp_path_factory):
    """`otaform sim scenarios/paper.json`: its output directory."""
    out = tmp_path_factory.mktemp("cli") / "paper"
    otaform_cli("sim", PAPER, "--out", out, "--no-plots")
    return out


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def bad_paper(tmp_path):
    doc = json.loads(PAPER.read_text())
    doc["runs"][1]["override"]["agents"] = {"dynamics": {"kappa": 1.2}}
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    return doc, path


def test_a_bad_scenario_raises_value_error_with_the_message_otaform_prints(tmp_path):
    doc, path = bad_paper(tmp_path)
    cli = otaform_cli("sim", path, "--out", tmp_path / "out", check=False)
    assert cli.returncode == 2, cli.stderr
    said = [line for line in cli.stderr.splitlines() if line.startswith("otaform: invalid")]
    assert len(said) == 1, cli.stderr
    expected = said[0][len("otaform: "):]
    assert "kappa = 1.2" in expected
    with pytest.raises(ValueError) as from_file:
        otaform.load(path)
    assert str(from_file.value) == expected
    with pytest.raises(ValueError) as from_dict:
        otaform.load(doc)
    assert str(from_dict.value) == expected
    (tmp_path / "cut.json").write_text('{"name": ')
    with pytest.raises(ValueError, match="cut.json: invalid JSON at line 1"):
        otaform.load(tmp_path / "cut.json")


def test_a_scenario_knows_its_runs():
    s = otaform.load(PAPER)
    assert [r["slug"] for r in s.runs] == ["run1-mu0-T0.1", "run2-mu-pi-2T-T0.1", "run3-mu-pi-2T-T1"]
    assert s.runs[0]["agents"] == 6 and s.runs[0]["rounds"] == 300
    assert otaform.load(PAPER, seed=7).hash != s.hash
    with pytest.raises(KeyError, match="expected one of run1-mu0-T0.1"):
        otaform.simulate(s, "nope")
    with pytest.raises(IndexError):
        otaform.simulate(s, 3)


@pytest.mark.parametrize("slug", ["run1-mu0-T0.1", "run2-mu-pi-2T-T0.1", "run3-mu-pi-2T-T1"])
def test_the_runs_files_are_otaform_sims_byte_for_byte(paper_cli, tmp_path, slug):
    otaform.simulate(PAPER, slug, out=tmp_path)
    for name in ("agents.csv", "rounds.csv", "weights.csv"):
        assert (tmp_path / slug / name).read_bytes() == (paper_cli / slug / name).read_bytes(), name


def test_the_arrays_are_the_numbers_of_agents_csv_and_rounds_csv(paper_cli):
    slug = "run2-mu-pi-2T-T0.1"
    r = otaform.simulate(PAPER, slug)
    n, rounds = r.agents, r.rounds
    assert (n, rounds) == (6, 300)
    assert r.positions.shape == (rounds + 1, n, 2) and r.headings.shape == (rounds + 1, n)
    assert r.references.shape == (rounds, n, 2) and r.held.dtype == bool
    agents = read_rows(paper_cli / slug / "agents.csv")
    assert len(agents) == (rounds + 1) * n
    for row in agents:
        k, i = int(row["k"]), int(row["agent"])
        assert r.t[k] == float(row["t"])
        assert r.positions[k, i, 0] == float(row["x"]) and r.positions[k, i, 1] == float(row["y"])
        assert r.headings[k, i] == float(row["heading"])
        if k < rounds:
            assert r.references[k, i, 0] == float(row["ref_x"])
            assert r.references[k, i, 1] == float(row["ref_y"])
    for row in read_rows(paper_cli / slug / "rounds.csv"):
        k = int(row["k"])
        assert r.mse[k] == float(row["mse"]) and r.disagreement[k] == float(row["disagreement"])
        if k < rounds:
            assert r.active_links[k] == int(row["active_links"])
            assert r.ota_transmissions[k] == int(row["ota_transmissions"]) == 3
            assert r.node_to_node_transmissions[k] == int(row["node_to_node_transmissions"])


def test_h_k_is_sparse_with_rows_summing_to_one_and_is_weights_csv(paper_cli):
    slug = "run1-mu0-T0.1"
    r = otaform.simulate(PAPER, slug)
    from scipy import sparse

    for k in range(r.rounds):
        h = r.H(k)
        assert sparse.issparse(h) and h.shape == (6, 6)
        assert np.all(h.data > 0)
        assert np.allclose(np.asarray(h.sum(axis=1)).ravel(), 1.0, rtol=0, atol=1e-12)
    weights = read_rows(paper_cli / slug / "weights.csv")
    assert len(weights) == len(r.weights_value)
    for row, k, i, j, h in zip(weights, r.weights_round, r.weights_row, r.weights_col,
                               r.weights_value):
        assert (int(row["k"]), int(row["i"]), int(row["j"]), float(row["h"])) == (k, i, j, h)
    with pytest.raises(IndexError):
        r.H(r.rounds)


def test_the_summary_and_the_theory_are_what_otaform_sim_and_analyze_write(paper_cli):
    runs = json.loads((paper_cli / "summary.json").read_text())["runs"]
    scenario = otaform.load(PAPER)
    for k, cli in enumerate(runs):
        r = otaform.simulate(scenario, k)
        assert r.analyze() == cli["theory"], cli["slug"]
        for key in ("mse_initial", "mse_final", "decay_rate", "outcome", "rounds", "transmissions",
                    "active_links", "hull_excess_max", "n_agents"):
            assert r.summary[key] == cli[key], (cli["slug"], key)


def test_a_sweep_yields_the_points_of_otaform_sweep(tmp_path):
    sweep = {
        "name": "tiny", "scenario": str(PAPER), "run": "run1-mu0-T0.1",
        "axes": [{"path": "timing/T", "label": "T [s]", "values": [0.1, 0.5]},
                 {"path": "timing/horizon", "label": "horizon [s]", "values": [5, 10]}],
        "seeds": [1, 2],
    }
    file = tmp_path / "tiny.json"
    file.write_text(json.dumps(sweep))
    otaform_cli("sweep", file, "--out", tmp_path / "cli", "--no-plots")
    cli = read_rows(tmp_path / "cli" / "sweep.csv")
    spec = otaform.load_sweep(file)
    assert len(spec) == 8 and spec.seeds == [1, 2] and spec.axes[0]["values"] == [0.1, 0.5]
    points = list(otaform.sweep(file, scratch=tmp_path / "scratch"))
    assert [p["point"] for p in points] == list(range(8))
    assert len(points) == len(cli)
    for p, row in zip(points, cli):
        assert p["error"] == ""
        assert p["values"] == {"timing/T": float(row["timing/T"]),
                               "timing/horizon": float(row["timing/horizon"])}
        assert p["seed"] == int(row["seed"]) and p["outcome"] == row["outcome"]
        for key in ("decay_rate", "mse_final", "mse_floor", "mse_floor_predicted", "T_min",
                    "theorem1_T_star", "theorem2_min_margin"):
            same = p[key] == float(row[key]) or (math.isnan(p[key]) and row[key] == "nan")
            assert same, (key, p[key], row[key])
        for key in ("theorem1", "theorem2"):
            assert p[key] == (row[key] == "certified"), key
    assert not any((tmp_path / "scratch").iterdir()), "every point's scratch folder is removed"


def test_the_gil_is_released_while_a_run_is_simulated():
    # A run of 300 s (3000 rounds) in a thread of its own; this thread notes the time as fast as
    # it can meanwhile. Holding the GIL, the simulator would leave it at most the one 5 ms switch
    # interval inside the C++ call: it must run throughout.
    doc = json.loads(PAPER.read_text())
    doc["base"]["timing"]["horizon"] = 300
    scenario = otaform.load(doc, base_dir=PAPER.parent)
    window = []

    def work():
        start = time.perf_counter()
        otaform._otaform.simulate(scenario, 0, None)
        window.extend([start, time.perf_counter()])

    worker = threading.Thread(target=work)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    start, end = window
    buckets = {int((s - start) / 0.01) for s in stamps if start < s < end}
    assert end - start > 0.05, "the run is too short to tell"
    assert len(buckets) >= 0.5 * (end - start) / 0.01, (len(buckets), end - start)


def test_the_radio_scenario_runs_in_python_as_in_the_cli(tmp_path):
    cli = tmp_path / "cli"
    otaform_cli("sim", RADIO, "--out", cli, "--no-plots")
    summary = json.loads((cli / "summary.json").read_text())["runs"]
    for k, entry in enumerate(summary):
        r = otaform.simulate(RADIO, k, out=tmp_path / "py")
        assert (tmp_path / "py" / entry["slug"] / "agents.csv").read_bytes() == \
            (cli / entry["slug"] / "agents.csv").read_bytes()
        assert r.summary["mse_final"] == entry["mse_final"]


def test_the_example_reproduces_the_papers_mse_figure(paper_cli, tmp_path):
    figure = tmp_path / "mse.png"
    done = subprocess.run([sys.executable, str(SOURCE / "python" / "examples" / "paper_mse.py"),
                           str(PAPER), str(figure)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    assert figure.stat().st_size > 10_000
    finals = json.loads(done.stdout.strip().splitlines()[-1])
    runs = json.loads((paper_cli / "summary.json").read_text())["runs"]
    assert finals == {r["slug"]: r["mse_final"] for r in runs}


def test_pip_installs_the_module_from_the_checkout(tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["OTAFORM_BUILD_DIR"] = str(BIN.parent)
    done = subprocess.run([str(venv / "bin" / "pip"), "install", "--no-build-isolation",
                           "--no-deps", "--no-index", str(SOURCE / "python")],
                          env=env, capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    used = subprocess.run([str(venv / "bin" / "python"), "-c",
                           "import otaform, sys; print(otaform.__file__); "
                           "print(otaform.simulate(sys.argv[1], 2).rounds)", str(PAPER)],
                          env=env, cwd=tmp_path, capture_output=True, text=True, check=False)
    assert used.returncode == 0, used.stderr
    where, rounds = used.stdout.split()
    assert where.startswith(str(venv)) and rounds == "30"
