"""The study's faster paths compute what the slower ones did: rank correlation
without scipy.stats, the trapezoid rule without scipy.integrate, table columns
read from Arrow buffers without pandas, figures drawn in a second process."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest
from scipy.integrate import trapezoid
from scipy.stats import spearmanr

from terradyn.design.ranking import column
from terradyn.design.sweep_metrics import _trapezoid
from terradyn.io.sweep_store import read_table, to_table
from terradyn.plotting._process import FigureProcess, draw_figures
from terradyn.study.findings import rank_correlation


def test_rank_correlation_is_scipys_spearman():
    rng = np.random.default_rng(3)
    for size in (2, 3, 10, 500):
        for ties in (False, True):
            a = rng.integers(0, 5, size).astype(float) if ties else rng.random(size)
            b = a * rng.choice([-1.0, 0.5], size) + rng.integers(0, 3, size)
            if (a == a[0]).all() or (b == b[0]).all():
                continue
            assert rank_correlation(a, b) == pytest.approx(spearmanr(a, b).statistic, abs=1e-15)
    assert np.isnan(rank_correlation([1.0, np.nan, 3.0], [1.0, 2.0, 3.0]))
    assert np.isnan(rank_correlation([1.0], [2.0]))
    with pytest.warns(RuntimeWarning, match="constant"):
        assert np.isnan(rank_correlation([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]))


def test_trapezoid_is_scipys_bit_for_bit():
    rng = np.random.default_rng(4)
    values, depths = rng.random((40, 101)), np.sort(rng.random(101))
    assert np.array_equal(_trapezoid(values, depths), trapezoid(values, depths, axis=1))


def test_columns_read_from_arrow_buffers_equal_to_numpy(tmp_path):
    columns = {"shape": np.arange(7, dtype=np.int64), "fz_N": np.linspace(-1, 1, 7)}
    columns["fz_N"][2] = np.nan  # NaN is a value, not a null
    table = pa.concat_tables([to_table(columns), to_table(columns)]).slice(3, 9)  # 2 chunks
    for name in columns:
        assert np.array_equal(column(table, name), table.column(name).to_numpy(), equal_nan=True)
    with_nulls = pa.table({"x": pa.array([1.0, None, 3.0])})
    assert np.isnan(column(with_nulls, "x")[1])  # nulls: pyarrow's own conversion
    path = tmp_path / "t.parquet"
    import pyarrow.parquet as pq

    pq.write_table(table, path)
    again, reference = read_table(path), pq.read_table(path)
    assert again.schema == reference.schema
    for name in columns:
        assert np.array_equal(column(again, name), column(reference, name), equal_nan=True)
    assert read_table(path, columns=["shape"]).column_names == ["shape"]


def test_figure_jobs_are_served_and_their_errors_raised_here(tmp_path):
    """The protocol of the second process, served in a thread (``multiprocessing.dummy``);
    the real second process draws the study's figures in conftest's ``small_study_rerun``,
    checked equal to the first run's files in test_study_outputs.py."""
    import multiprocessing.dummy

    depths = np.linspace(0, 0.05, 11)
    curves = {"a": (depths, -depths, 3 * depths), "b": (depths, depths, 2 * depths)}
    jobs = [("curves", "plot_force_depth", (curves,), {"intrusion_angle": 0.5})]
    here, there = tmp_path / "here", tmp_path / "there"
    here.mkdir(), there.mkdir()
    with FigureProcess(context=multiprocessing.dummy) as drawer:
        assert drawer._process is not None  # served, not drawn at wait()
        drawer.submit([("bad", "no_such_figure", (), {})], there)
        with pytest.raises(AttributeError, match="no_such_figure"):
            drawer.wait()  # the figure's own error, raised here
        drawer.submit(jobs, there)
        assert drawer.wait() == ["curves"]
    assert draw_figures(jobs, here) == ["curves"]
    assert (there / "curves.png").read_bytes() == (here / "curves.png").read_bytes()


def test_both_processes_draw_from_one_queue_in_the_order_submitted(tmp_path):
    """Jobs submitted in two rounds are all drawn, whoever takes them (the second
    process, served in a thread here, or this one at wait()); wait() names them in
    the order submitted; a stopped second process leaves every job to this one."""
    import multiprocessing.dummy

    depths = np.linspace(0, 0.05, 11)
    jobs = [
        (f"curve{i}", "plot_force_depth", ({"a": (depths, -depths, (i + 1) * depths)},),
         {"intrusion_angle": 0.5})
        for i in range(4)
    ]  # fmt: skip
    with FigureProcess(context=multiprocessing.dummy) as drawer:
        drawer.submit(jobs[:3], tmp_path)
        drawer.submit(jobs[3:], tmp_path)
        assert drawer.wait() == [name for name, *_ in jobs]
        assert drawer.wait() == []  # nothing left over
        drawer.abort()  # no second process any more: this one draws
        drawer.submit(jobs[:1], tmp_path / "again")
        (tmp_path / "again").mkdir()
        assert drawer.wait() == ["curve0"]
    for name, *_ in jobs:
        assert (tmp_path / f"{name}.png").stat().st_size > 0
    again = (tmp_path / "again" / "curve0.png").read_bytes()
    assert again == (tmp_path / "curve0.png").read_bytes()


def test_the_laws_figure_drawn_from_evaluated_grids_is_the_same_and_loads_no_numba(tmp_path):
    # the study evaluates its laws where numba is loaded and hands the figure process the
    # grids: the figure is the same (meshes equal), and drawing it imports no numba
    import subprocess
    import sys

    from terradyn import materials
    from terradyn.plotting.core import law_grids, plot_laws

    laws = [materials.get("demo-powder"), materials.get("glass-beads")]
    options = {"mode": "shape", "resolution": 13}
    values = law_grids(laws, **options)
    drawn = plot_laws(laws, difference=True, values=values, **options)
    again = plot_laws(laws, difference=True, **options)
    assert drawn.artists.keys() == again.artists.keys()
    for key, mesh in drawn.artists.items():
        if hasattr(mesh, "get_array") and not key.endswith("colorbar"):
            assert np.array_equal(mesh.get_array(), again.artists[key].get_array())
    with pytest.raises(ValueError, match="law_grids"):
        plot_laws(laws, values=values, mode="shape", resolution=7)
    job = ("laws", "plot_laws", (laws,), {"difference": True, "values": values, **options})
    import pickle

    (tmp_path / "job.pkl").write_bytes(pickle.dumps(job))
    script = (
        "import pickle, sys; from pathlib import Path\n"
        "from terradyn.plotting import design\n"
        "from terradyn.plotting._process import draw_figures\n"
        "design._warm_up()\n"
        f"job = pickle.loads(Path({str(tmp_path / 'job.pkl')!r}).read_bytes())\n"
        f"draw_figures([job], {str(tmp_path)!r})\n"
        "print('numba' in sys.modules)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "False"
    assert (tmp_path / "laws.png").stat().st_size > 0


def test_sweeps_in_a_reused_geometry_block_share_chunks_and_compute_the_same():
    # the study's three sweeps share each chunk's geometry; the columns are those of
    # sweeps that build their own, for another material and without shadowing too
    from terradyn import materials
    from terradyn.design import sweep_metrics
    from terradyn.design.families import default_family
    from terradyn.design.sweep_spec import SweepSpec

    family = default_family()
    specs = [
        SweepSpec(family, materials.get("demo-powder"), n_depths=11),
        SweepSpec(family, materials.get("glass-beads"), n_depths=11),
        SweepSpec(family, materials.get("demo-powder"), n_depths=11, shadowing=False),
    ]
    alone = [sweep_metrics.sweep_chunk(spec, 10, 30)[0] for spec in specs]
    built, screened = [], []
    original, screen = sweep_metrics._chunk_geometry, sweep_metrics.screened_translation

    def counting(*args):
        result = original(*args)
        built.append(result[1])
        return result

    def counting_screens(*args, **options):
        screened.append(args[3])  # the direction
        return screen(*args, **options)

    with sweep_metrics.reused_geometry():
        sweep_metrics._chunk_geometry = counting
        sweep_metrics.screened_translation = counting_screens
        try:
            shared = [sweep_metrics.sweep_chunk(spec, 10, 30)[0] for spec in specs]
            other_depths = SweepSpec(family, materials.get("demo-powder"), n_depths=21)
            sweep_metrics.sweep_chunk(other_depths, 10, 30)
        finally:
            sweep_metrics._chunk_geometry = original
            sweep_metrics.screened_translation = screen
    assert built[0] is built[1] is built[2]  # one geometry for the three sweeps
    assert built[3] is not built[0]  # other depths: built again
    angles = len(specs[0].intrusion_angles)
    # screened once per angle for both shadowed laws, and again for the other geometry
    assert len(screened) == 2 * angles
    assert sweep_metrics._REUSED.get() is None  # released with the block
    for mine, reference in zip(shared, alone, strict=True):
        assert mine.keys() == reference.keys()
        for name in mine:
            assert np.array_equal(mine[name], reference[name], equal_nan=True), name


def test_a_given_figure_process_draws_every_figure_and_is_left_open(
    monkeypatch, tmp_path, study_family
):
    # where no folder of the system's can be made for the laws' figure, it is queued with
    # the others (drawn ahead and copied in otherwise: the studies of conftest.py); a
    # FigureProcess the caller started is used and left open for the caller to close
    import multiprocessing.dummy
    import tempfile

    from terradyn.study.runner import FIGURE_NAMES, run_study

    def refuse(*args, **kwargs):
        raise PermissionError("no temporary folder here")

    monkeypatch.setattr(tempfile, "TemporaryDirectory", refuse)
    with FigureProcess(context=multiprocessing.dummy) as drawer:
        result = run_study(
            tmp_path / "out", family=study_family, k=2, run_optimizer=False,
            figure_process=drawer,
        )  # fmt: skip
        assert drawer._process is not None  # still open
    assert list(result.figures) == list(FIGURE_NAMES)
    for path in result.figures.values():
        assert path.stat().st_size > 0
    assert sorted(p.name for p in (tmp_path / "out" / "figures").glob("*.png")) == sorted(
        f"{name}.png" for name in FIGURE_NAMES
    )
