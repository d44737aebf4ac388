"""The benchmarks' own arithmetic and parsing (perf/): on text the tools really print, and
on made-up runs whose errors are known."""
import numpy as np
import pytest

from terratire.perf.bench_rolling import CONTRACT, OUTSIDE_CONTRACT, contract_errors
from terratire.perf.profile_rolling import ROW

# taichi 1.7.4's ti.profiler.print_kernel_profiler_info("count") on the CPU
PROFILER_LINES = """\
=========================================================================
Kernel Profiler(count, default) @ X64
=========================================================================
[      %     total   count |      min       avg       max   ] Kernel name
-------------------------------------------------------------------------
[ 28.55%   0.273 s    250x |    0.713     1.091     3.697 ms] kernel_fast_stress_c124_0_kernel_1_range_for
[  0.02%   0.000 s    250x |    0.000     0.001     0.005 ms] kernel_fast_displace_c128_0_kernel_0_serial
-------------------------------------------------------------------------
[100.00%] Total execution time:   0.956 s   number of results: 31
=========================================================================
"""


def test_profile_reads_every_task_row_of_taichis_table_and_nothing_else():
    rows = ROW.findall(PROFILER_LINES)
    assert [r[6] for r in rows] == ["kernel_fast_stress_c124_0_kernel_1_range_for",
                                    "kernel_fast_displace_c128_0_kernel_0_serial"]
    share, total, count, lo, mean, hi, _ = rows[0]
    assert (float(share), float(total), int(count)) == (28.55, 0.273, 250)
    assert (float(lo), float(mean), float(hi)) == (0.713, 1.091, 3.697)


def test_contract_errors_are_relative_to_the_exact_run_and_report_the_displacement_work_apart():
    """bench rolling's errors of a fast run against an exact one: the means and the total
    energy relative to the exact value, the fields relative to the exact field's largest
    value, and the one-soil displacement work's total beside the contract (no limit)."""
    rng = np.random.default_rng(3)
    fields = {k: rng.uniform(0.5, 1.0, (4, 3, 2)) for k in ("density_change", "sigma_z_max", "energy")}
    fields["mass_per_area"] = np.full((4, 3), 80.0)
    fields["displacement_work"] = np.full((4, 3), 2.0)
    means = {"fx_n": 200.0, "my_nm": 300.0, "sinkage_m": 0.05, "rut_depth_m": 0.04}
    exact = (means, 1000.0, fields, 1.0)
    fast_fields = {k: v.copy() for k, v in fields.items()}
    fast_fields["sigma_z_max"][1, 2, 0] += 0.01 * fields["sigma_z_max"].max()
    fast_fields["displacement_work"] *= 1.08
    fast = (means | {"fx_n": 202.0}, 1010.0, fast_fields, 1.0)
    err = contract_errors(exact, fast)
    assert set(CONTRACT) <= set(err) and set(OUTSIDE_CONTRACT) <= set(err)
    assert not set(OUTSIDE_CONTRACT) & set(CONTRACT)
    assert err["fx_n"] == pytest.approx(0.01)
    assert err["energy_j"] == pytest.approx(0.01)
    assert err["sigma_z_max"] == pytest.approx(0.01)
    assert err["density_change"] == err["energy"] == err["my_nm"] == 0.0
    assert err["displacement_work_j"] == pytest.approx(0.08)
    assert err["mass_per_area"] == 0.0


def test_ab_rolling_ratios_are_of_median_blocks_to_the_first_variant_and_variants_parse():
    """perf/ab_rolling: the median of an even count is the upper middle block (one that was
    measured), the fastest block is the least, the ratio is each median over the first
    variant's; a variant is a name and KEY=VALUE overrides, and a bare KEY=VALUE as a name,
    a word without "=" or a run.* key (all variants share one backend) is refused."""
    from terratire.perf.ab_rolling import DEFAULT_VARIANTS, parse_variants, summarise

    rows = summarise([{"variant": "a", "overrides": [], "wall_per_sim": [0.5, 0.3, 0.9, 0.4]},
                      {"variant": "b", "overrides": ["x=1"], "wall_per_sim": [0.2, 1.0, 0.1]}])
    assert rows[0]["median"] == 0.5 and rows[0]["fastest"] == 0.3
    assert rows[1]["median"] == 0.2 and rows[1]["ratio_to_first"] == pytest.approx(0.2 / 0.5)
    assert rows[0]["ratio_to_first"] == 1.0
    assert parse_variants(None) == DEFAULT_VARIANTS
    assert parse_variants([["exact", "stress.update=exact", "stress.cutoff=1e-2"]]) == \
        (("exact", ("stress.update=exact", "stress.cutoff=1e-2")),)
    with pytest.raises(SystemExit, match="'oops' is not KEY=VALUE"):
        parse_variants([["bad", "oops"]])
    with pytest.raises(SystemExit, match="the first word is the variant's name"):
        parse_variants([["stress.update=exact"]])
    with pytest.raises(SystemExit, match="run.\\* keys are not taken"):
        parse_variants([["f64", "run.precision=f64"]])


def test_bench_rolling_keeps_each_rows_median_round_and_every_sample():
    """bench_rolling.median_rows: per row its median round (of an even count the upper
    middle one), with every round's wall/sim in round order."""
    from terratire.perf.bench_rolling import median_rows

    samples = [{"case": "reference", "precision": "f32", "threads": th, "wall_per_sim": w, "round": k}
               for k, (w1, w2) in enumerate([(1.0, 0.6), (0.7, 0.5), (1.3, 0.4)]) for th, w in ((1, w1), (2, w2))]
    rows = {r["threads"]: r for r in median_rows(samples)}
    assert rows[1]["wall_per_sim"] == 1.0 and rows[1]["round"] == 0
    assert rows[2]["wall_per_sim"] == 0.5 and rows[2]["round"] == 1
    assert rows[1]["wall_per_sim_samples"] == [1.0, 0.7, 1.3]
    even = {r["threads"]: r for r in median_rows([r for r in samples if r["round"] < 2])}
    assert even[1]["round"] == 0 and even[2]["round"] == 0        # 1.0 of (0.7, 1.0); 0.6 of (0.5, 0.6)


def test_counts_on_the_command_line_are_whole_and_positive():
    import argparse

    from terratire.perf.common import positive_int

    assert positive_int("3") == 3
    for bad in ("0", "-2", "1.5", "x"):
        with pytest.raises(argparse.ArgumentTypeError, match="whole number >= 1"):
            positive_int(bad)


def test_bench_cores_speedups_are_over_the_same_rounds_one_thread_row():
    """perf/bench_cores: a row's speed-up is its round's one-thread time per element-step
    over its own, kernel by kernel (a round starts the backend anew, so rounds are not mixed)."""
    from terratire.perf.bench_cores import speedups

    rows = speedups([
        {"round": 0, "kernel": "throughput", "threads": 1, "ns_per_element_step": 0.5},
        {"round": 0, "kernel": "throughput", "threads": 2, "ns_per_element_step": 0.5},
        {"round": 0, "kernel": "latency", "threads": 1, "ns_per_element_step": 6.0},
        {"round": 0, "kernel": "latency", "threads": 2, "ns_per_element_step": 3.0},
        {"round": 1, "kernel": "throughput", "threads": 1, "ns_per_element_step": 0.4},
        {"round": 1, "kernel": "throughput", "threads": 2, "ns_per_element_step": 0.2},
        {"round": 2, "kernel": "latency", "threads": 2, "ns_per_element_step": 3.0},
    ])
    assert [r["speedup"] for r in rows] == [1.0, 1.0, 1.0, 2.0, 1.0, 2.0, None]


def test_bench_cores_runs_its_kernels_on_one_thread(ti32, tmp_path):
    """perf/bench_cores end to end on one thread, one round: both kernels timed, the JSON written."""
    import json

    from terratire.perf import bench_cores

    bench_cores.main(["--threads", "1", "--rounds", "1", "--repeats", "2", "--out", str(tmp_path)])
    rec = json.loads((tmp_path / "bench_cores.json").read_text())
    assert sorted(r["kernel"] for r in rec["rows"]) == ["latency", "throughput"]
    for r in rec["rows"]:
        assert r["elements"] == bench_cores.ELEMENTS_PER_THREAD and r["steps"] > 0
        assert r["ns_per_element_step"] == pytest.approx(r["s"] / (r["elements"] * r["steps"]) * 1e9)
    # without a one-thread row there is no speed-up to give, and the results are still written
    bench_cores.main(["--threads", "2", "--rounds", "1", "--repeats", "1", "--out", str(tmp_path / "two")])
    rec = json.loads((tmp_path / "two" / "bench_cores.json").read_text())
    assert len(rec["rows"]) == 2 and all(r["speedup"] is None and r["threads"] == 2 for r in rec["rows"])


def test_bench_rolling_thread_ratios_of_wall_and_of_the_cores_probe():
    """perf/bench_rolling.thread_ratios: per case the one-thread row over each other's, of
    wall/sim and of the throughput probe timed after the row (none where a row has no probe,
    or the case no one-thread row)."""
    from terratire.perf.bench_rolling import thread_ratios

    rows = [{"case": "reference", "precision": "f32", "threads": 1, "wall_per_sim": 0.6,
             "cores_probe_ns_per_element_step": 0.5},
            {"case": "reference", "precision": "f32", "threads": 2, "wall_per_sim": 0.4,
             "cores_probe_ns_per_element_step": 0.5},
            {"case": "fast", "precision": "f32", "threads": 1, "wall_per_sim": 0.2,
             "cores_probe_ns_per_element_step": 0.5},
            {"case": "fast", "precision": "f32", "threads": 2, "wall_per_sim": 0.1,
             "cores_probe_ns_per_element_step": None},
            {"case": "scm", "precision": "f32", "threads": 2, "wall_per_sim": 0.1,
             "cores_probe_ns_per_element_step": 0.25}]
    speedups, probes = thread_ratios(rows, ["reference", "fast", "scm"], "f32")
    assert speedups == {"reference": {2: pytest.approx(1.5)}, "fast": {2: pytest.approx(2.0)}}
    assert probes == {"reference": {2: pytest.approx(1.0)}, "fast": {}}


def test_benchmark_json_records_the_commit_and_whether_the_tree_was_dirty(tmp_path, monkeypatch):
    """perf.common.write_results' ``source``: the commit and the dirty flag of a checkout
    (engine.outputs.git_commit / git_tree_dirty), None outside one; a tracked file's edit
    makes the tree dirty, an untracked file does not."""
    import json
    import shutil
    import subprocess

    from terratire.engine import outputs
    from terratire.perf import common

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    repo = tmp_path / "repo"
    repo.mkdir()
    git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(git + ["init", "-q"], check=True)
    (repo / "a.txt").write_text("one\n")
    subprocess.run(git + ["add", "a.txt"], check=True)
    subprocess.run(git + ["commit", "-q", "-m", "a"], check=True)
    head = subprocess.run(git + ["rev-parse", "HEAD"], check=True, capture_output=True, text=True).stdout.strip()
    assert outputs.git_commit(repo) == head and len(head) == 40
    assert outputs.git_tree_dirty(repo) is False
    (repo / "new.txt").write_text("untracked\n")
    assert outputs.git_tree_dirty(repo) is False
    (repo / "a.txt").write_text("two\n")
    assert outputs.git_tree_dirty(repo) is True
    plain = tmp_path / "not_a_checkout"
    plain.mkdir()
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))
    assert outputs.git_commit(plain) is None and outputs.git_tree_dirty(plain) is None

    monkeypatch.setattr(outputs, "git_commit", lambda where=None: head)
    monkeypatch.setattr(outputs, "git_tree_dirty", lambda where=None: True)
    common.write_results(tmp_path / "out", "probe", [{"x": 1}])
    rec = json.loads((tmp_path / "out" / "bench_probe.json").read_text())
    assert rec["source"] == {"git_commit": head, "tree_dirty": True} and rec["rows"] == [{"x": 1}]
