"""The animation has the frames it should, in GIF and MP4; errors are RollerRacerErrors."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from PIL import Image

import rollerracer as rr
from rollerracer.errors import InvalidParameterError, OutputError, RollerRacerError
from rollerracer.plotting import animate as anim


@pytest.fixture(scope="module")
def traj():
    p = rr.preset("fig8")
    return rr.simulate(p.params, p.control, 20.0, **p.initial, samples=401)


def test_gif_has_fps_times_duration_frames(tmp_path, traj):
    out = tmp_path / "run.gif"
    result = anim.animate(traj, out, fps=5, duration=2.0, progress=False, size_px=160)
    assert result.frames == 10 and result.fps == 5
    np.testing.assert_allclose(result.times, np.linspace(0.0, 20.0, 10))
    with Image.open(out) as gif:
        assert gif.n_frames == 10
        assert gif.size == (160, 160)
        assert gif.info["duration"] == 200
    assert not list(tmp_path.glob(".*.tmp"))  # written atomically, nothing left behind


def test_frames_differ_as_the_racer_moves(tmp_path, traj):
    out = tmp_path / "run.gif"
    anim.animate(traj, out, fps=2, duration=1.5, progress=False, size_px=160)
    with Image.open(out) as gif:
        gif.seek(0)
        first = np.asarray(gif.convert("RGB")).copy()
        gif.seek(gif.n_frames - 1)
        last = np.asarray(gif.convert("RGB"))
    assert np.any(first != last)


def test_mp4_without_imageio_ffmpeg_says_how_to_install(tmp_path, traj, monkeypatch):
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)
    with pytest.raises(anim.VideoBackendError, match=r"pip install 'rollerracer\[video\]'"):
        anim.animate(traj, tmp_path / "run.mp4", progress=False)
    assert issubclass(anim.VideoBackendError, RollerRacerError)
    assert not (tmp_path / "run.mp4").exists()


def test_mp4_is_written_with_imageio_ffmpeg(tmp_path, traj):
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "run.mp4"
    result = anim.animate(traj, out, fps=5, duration=1.0, progress=False, size_px=160)
    assert result.frames == 5
    assert out.stat().st_size > 1000
    assert out.read_bytes()[4:8] == b"ftyp"  # an MP4 container


def test_unknown_suffix_and_bad_fps(tmp_path, traj):
    with pytest.raises(OutputError, match="use .gif or .mp4"):
        anim.animate(traj, tmp_path / "run.avi", progress=False)
    with pytest.raises(InvalidParameterError, match="fps"):
        anim.frame_times(traj, fps=0)
    with pytest.raises(InvalidParameterError, match="duration"):
        anim.frame_times(traj, fps=5, duration=-1.0)


def test_view_follows_a_racer_that_leaves_the_frame():
    x = np.linspace(0.0, 500.0, 101)
    view = anim._View(x, np.zeros_like(x), length=4.0)
    assert view.follow
    for xi in x:
        x0, x1, _, _ = view.update(np.array([xi, 0.0]))
        assert x0 <= xi <= x1
    small = anim._View(np.array([0.0, 3.0]), np.array([0.0, 1.0]), length=4.0)
    assert not small.follow
