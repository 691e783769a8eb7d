"""Figures: non-empty PNGs with the expected content, from a synthetic run directory."""

import matplotlib
import numpy as np
import pytest

from seawall.io.results import read_results
from seawall.reduce import figures as plots
from testkit.dumps import write_run_dir

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _png_ok(path):
    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC
    assert len(data) > 5000  # axes, labels and lines, not a blank canvas
    img = matplotlib.image.imread(path)
    # more than one colour: something was drawn
    assert np.unique(img.reshape(-1, img.shape[-1]), axis=0).shape[0] > 10


@pytest.fixture
def run_dir(tmp_path):
    write_run_dir(tmp_path / "run", n_frames=10)
    return tmp_path / "run"


def test_plot_run_makes_every_figure(run_dir):
    backend = matplotlib.get_backend()
    made = plots.plot_run(run_dir)
    names = sorted(p.name for p in made)
    assert names == ["fig3_paddle.png", "fig6_snapshot.png", "fig7_profiles.png",
                     "wall_force.png"]
    for p in made:
        assert p.parent == run_dir / "figures"
        _png_ok(p)
    assert (run_dir / "results.h5").is_file()  # reduced on the way
    assert matplotlib.get_backend() == backend  # no global backend switch


def test_plot_run_skips_what_the_run_lacks(tmp_path):
    write_run_dir(tmp_path, n_frames=4, paddle=False, snapshot=False)
    made = plots.plot_run(tmp_path, tmp_path / "out")
    assert sorted(p.name for p in made) == ["fig7_profiles.png", "wall_force.png"]
    with pytest.raises(ValueError, match="no paddle"):
        plots.fig3_paddle(tmp_path / "results.h5", tmp_path / "x.png")
    with pytest.raises(FileNotFoundError, match="dump.snap"):
        plots.fig6_snapshot(tmp_path, tmp_path / "x.png")


def test_profile_frames_nearest_or_fewer():
    t = np.arange(0, 45.0, 0.5)
    assert plots.profile_frames(t) == [20, 40, 60, 80]
    short = np.arange(0, 22.0, 0.5)  # a 21.5 s run: only 10 s and 20 s
    assert plots.profile_frames(short) == [20, 40]
    tiny = np.arange(5) * 0.005  # a run far shorter than 10 s: its last frame
    assert plots.profile_frames(tiny) == [4]
    assert plots.profile_frames([]) == []
    assert plots.profile_frames(t, wanted=(10.1, 10.2)) == [20]


def test_fig7_panels_follow_the_times(run_dir, tmp_path):
    plots.plot_run(run_dir)
    r = read_results(run_dir / "results.h5")
    one = plots.fig7_profiles(r, tmp_path / "one.png", times=(0.0,))
    two = plots.fig7_profiles(r, tmp_path / "two.png", times=(0.0, 0.004))
    w1 = matplotlib.image.imread(one).shape[1]
    w2 = matplotlib.image.imread(two).shape[1]
    assert w2 > 1.5 * w1  # one panel per picked frame


def test_fig6_snapshot_at_a_time(run_dir, tmp_path):
    plots.plot_run(run_dir)
    path = plots.fig6_snapshot(run_dir, tmp_path / "f6.png", time=0.02)
    _png_ok(path)


def test_profile_frames_take_the_end_time_within_one_dump_interval():
    from seawall.reduce.figures import profile_frames

    times = np.arange(0, 8059) * 63 * 7.878787878787879e-05  # the demo: every 63 steps, last 39.997 s
    assert times[-1] < 40.0 - 0.5 * (times[1] - times[0])
    picked = profile_frames(times, (10, 20, 30, 40))
    assert len(picked) == 4 and picked[-1] == len(times) - 1
    assert profile_frames(times, (50,)) == [len(times) - 1]  # beyond the run: the last frame
