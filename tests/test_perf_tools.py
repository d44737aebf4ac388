"""The benchmarks' own parsing (perf/), on text the tools really print."""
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
