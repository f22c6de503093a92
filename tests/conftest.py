import json

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from click.testing import CliRunner

from sinscli.cli.main import cli

# ------------------------------------------------------------------ the two test tiers
# `make test` runs `-m "not slow"` (unit and contract tests, two in parallel); `make test-all`
# and CI run everything. Marked `slow` here, by module or by test (every parametrisation),
# each with why: what starts another Python process (its start and imports cost seconds on a
# loaded machine) or sends one signals, what starts a Dask cluster, and what takes seconds by
# itself (times in parentheses: --durations on the 2-core machine, busy, rough). A new test of
# that kind belongs in these lists.
SLOW_MODULES = {
    "test_alignment_study": "a Monte Carlo alignment study (7 s fixture)",
    "test_chapter5": "the chapter-5 stand runs (7 s fixture) and their report items",
    "test_distributed_cluster": "Dask scheduler, workers and LocalClusters as processes",
    "test_noise_coverage": "a Monte Carlo of Allan fits (20 s fixture)",
    "test_noise_report": "the noise figures (5 s fixture)",
    "test_numba_start": "a fresh interpreter's first kernel call",
    "test_report": "report items built from a run folder (5 s fixture; all of them 27 s)",
}
#: "module::test" (every parametrisation) or "module::test[id]" (that one)
SLOW_TESTS = {
    "test_advise::test_random_environments_advice_holds_in_simulation":
        "20 environments advised and simulated (20 s)",
    "test_bad_input_catalogue::test_kernels_work_when_install_and_home_cannot_be_written":
        "a child interpreter that compiles the kernels with no cache (25 s)",
    "test_calibration_coverage::test_ferraris_session_scatter_coverage": "a Monte Carlo (5 s)",
    "test_calibration_coverage::test_test_rotations_session_scatter_coverage":
        "a Monte Carlo (3 s)",
    "test_cli_foundation::test_help_does_not_import_numpy": "a child interpreter",
    "test_cli_options::test_progress_bar_on_a_terminal_only_without_q[report]":
        "builds a report item (2 s)",
    "test_cli_options::test_quiet_means_silent[report]": "builds a report item (2 s)",
    "test_compensation_cli::test_sweep_and_integrate_with_model13": "sweep and runs (2 s)",
    "test_compensation_report::test_fig9_and_reduction_items": "builds report figures (3 s)",
    "test_distributed::test_a_damaged_part_is_computed_again": "a child killed by a signal",
    "test_distributed::test_ctrl_c_keeps_finished_tasks_and_says_so": "a child sent SIGINT",
    "test_distributed::test_in_process_runs_never_import_dask": "a child interpreter",
    "test_distributed::test_kept_tasks_without_resume_are_refused_unless_force":
        "a child killed (`interrupted`)",
    "test_distributed::test_killed_run_resumes_to_the_same_bytes_without_redoing":
        "a child killed by a signal",
    "test_distributed::test_manifest_records_what_the_parts_belong_to":
        "a child killed (`interrupted`)",
    "test_distributed::test_no_task_module_imports_dask_at_import_time": "a child interpreter",
    "test_distributed::test_progress_counts_finished_and_resumed_tasks":
        "a child killed (`interrupted`)",
    "test_distributed::test_resume_of_another_run_is_refused": "a child killed (`interrupted`)",
    "test_distributed::test_resume_with_another_seed_is_refused": "a child killed (`interrupted`)",
    "test_distributed::test_scheduler_without_dask_is_refused_in_one_line": "child interpreters",
    "test_distributed::test_sigterm_keeps_finished_tasks": "a child sent SIGTERM",
    "test_drift_fourth::test_sympy_fourth_order_coefficient_of_three_approximations_at_zero_phase":
        "sympy series (2 s)",
    "test_drift_fourth::test_sympy_words_of_picard_and_bortz": "sympy series (15 s)",
    "test_drift_sixth::test_eighth_order_law_within_one_percent_long_record":
        "20-period simulations of every method at 36 points (0.5 s each, 30 s in all)",
    "test_law_speed_equivalence::test_vectorised_law_equals_the_law_point_by_point":
        "the law point by point (2.5 s)",
    "test_noise_cli::test_artefacts_and_their_names": "a child interpreter (`sinscli info`)",
    "test_noise_cli::test_increments_and_rates_give_one_curve": "Allan fits (1.5 s)",
    "test_noise_cli::test_simulated_session_round_trip": "Allan fits of long records (3 s)",
    "test_noise_cli::test_window_section_and_detection_choose_the_rows":
        "Allan fits of long records (3 s)",
    "test_real_recordings::test_the_real_report_items_say_the_targets_are_met":
        "builds the real recordings' report items (3 s)",
    "test_repo_imports::test_closure_covers_what_commands_load": "child interpreters",
    "test_report_items::test_fig5_and_fig6_facet_two_amplitudes_and_fig7_refuses_them":
        "builds report figures (4 s)",
    "test_report_items::test_fig6_caption_follows_the_sign_of_the_ratio":
        "builds report figures (2 s)",
    "test_whole_outputs::test_killed_between_writes": "a child killed by SIGKILL",
    "test_whole_outputs::test_report_is_written_whole_or_not_at_all": "builds a report (3 s)",
    "test_whole_outputs::test_report_rerun_after_a_kill_is_not_refused_for_its_temporaries":
        "a child killed by SIGKILL",
    "test_whole_outputs::test_sigterm_or_ctrl_c_between_writes_cleans_up":
        "a child sent SIGTERM / SIGINT",
}
#: help examples (test_help_examples) that start a Dask LocalCluster, or run a Monte Carlo
#: alignment study (2 s)
SLOW_EXAMPLES = ("--scheduler processes", "align --study")


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__
        if (module in SLOW_MODULES or f"{module}::{item.originalname}" in SLOW_TESTS
                or f"{module}::{item.name}" in SLOW_TESTS
                or (module == "test_help_examples"
                    and any(e in item.name for e in SLOW_EXAMPLES))):
            item.add_marker(pytest.mark.slow)


@pytest.fixture
def run():
    """Invoke the CLI; returns the click Result (stderr kept separate)."""
    runner = CliRunner()

    def _run(*args):
        return runner.invoke(cli, [str(a) for a in args], catch_exceptions=False)
    return _run


def write_raw_parquet(path, df, meta=None):
    """A Parquet file with arbitrary (possibly wrong) sinscli metadata."""
    table = pa.Table.from_pandas(df, preserve_index=False)
    if meta is not None:
        table = table.replace_schema_metadata({b"sinscli": json.dumps(meta).encode()})
    pq.write_table(table, path)


def imu_frame(n=50, h=0.01):
    t = h * np.arange(1, n + 1)
    df = pd.DataFrame({"t": t, "gyro_x": np.full(n, 1e-4), "gyro_y": np.zeros(n),
                       "gyro_z": np.zeros(n)})
    units = {"t": "s", "gyro_x": "rad", "gyro_y": "rad", "gyro_z": "rad"}
    meta = {"schema": "imu", "schema_version": 1, "units": units, "gyro_kind": "increment",
            "accel_kind": "specific_force", "sample_interval_s": h, "frame": "enu-rfu"}
    return df, units, meta


def command_tree():
    """Every (command path, click command) of `sinscli`, groups and their leaves, walked from
    the command table (so a new command is covered without listing it)."""
    from click import Context, Group

    out = [([], cli)]

    def walk(group, path):
        ctx = Context(group)
        for name in group.list_commands(ctx):
            cmd = group.get_command(ctx, name)
            out.append((path + [name], cmd))
            if isinstance(cmd, Group):
                walk(cmd, path + [name])
    walk(cli, [])
    return out
