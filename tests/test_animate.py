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


def _colour_tables(data: bytes):
    """The global colour table and the local table of every image of a GIF (None if absent),
    read from the blocks of the file (GIF89a specification), independently of Pillow."""
    assert data[:6] in (b"GIF87a", b"GIF89a")
    packed, pos = data[10], 13
    table = None
    if packed & 0x80:
        size = 3 * 2 ** ((packed & 7) + 1)
        table, pos = data[pos:pos + size], pos + size
    local = []

    def skip_sub_blocks(pos):
        while data[pos]:
            pos += data[pos] + 1
        return pos + 1

    while data[pos] != 0x3B:
        if data[pos] == 0x21:  # extension: label, then sub-blocks
            pos = skip_sub_blocks(pos + 2)
        else:  # image descriptor
            assert data[pos] == 0x2C
            packed, pos = data[pos + 9], pos + 10
            if packed & 0x80:
                size = 3 * 2 ** ((packed & 7) + 1)
                local.append(data[pos:pos + size])
                pos += size
            else:
                local.append(None)
            pos = skip_sub_blocks(pos + 1)  # LZW minimum code size, then the data
    return table, local


def test_one_palette_for_every_gif_frame(tmp_path):
    p = rr.preset("fig10c")
    traj = rr.simulate(p.params, p.control, 60.0, samples=2001)
    out = tmp_path / "run.gif"
    anim.animate(traj, out, fps=3, duration=2.0, progress=False, size_px=128)
    table, local = _colour_tables(out.read_bytes())
    assert table is not None and len(local) == 6
    assert local == [None] * 6  # no frame has a palette of its own
    palette = {tuple(table[i:i + 3]) for i in range(0, len(table), 3)}
    with Image.open(out) as gif:
        corners = set()
        for i in range(gif.n_frames):
            gif.seek(i)
            rgb = np.asarray(gif.convert("RGB"))
            assert {tuple(c) for c in np.unique(rgb.reshape(-1, 3), axis=0)} <= palette
            corners.add(tuple(rgb[1, 1]))
    assert corners == {(255, 255, 255)}  # the white background stays exactly white


def test_progress_without_a_terminal_is_one_line_per_frame(tmp_path, traj, capsys):
    # capsys's stderr is no terminal: plain lines, the total (4 fps * 4 s) known from the first
    anim.animate(traj, tmp_path / "run.gif", fps=4, duration=4.0, progress=True, size_px=64)
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 16 and "\r" not in err
    assert [line.split()[2] for line in lines] == [f"{i}/16" for i in range(1, 17)]
    assert lines[0].startswith("animating run.gif: 1/16 frame done")


def test_no_progress_writes_nothing(tmp_path, traj, capsys):
    anim.animate(traj, tmp_path / "run.gif", fps=2, duration=1.0, progress=False, size_px=64)
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("span", [0.5, 3.0, 7.9, 8.1, 40.0, 500.0])
def test_the_racer_fills_a_readable_part_of_the_view(span):
    """The racer (length c1 + c2) spans at least a tenth of the view's width."""
    length = 4.0
    x = np.linspace(0.0, span * length, 200)
    view = anim._View(x, 0.3 * x, length)
    x0, x1, _, _ = view.update(np.array([x[0], 0.0]))
    assert length / (x1 - x0) >= 1 / 11


def test_title_text_is_legible_at_the_default_size(tmp_path, traj):
    """The first title line is drawn at least 9 pixels tall in a default (480 px) frame."""
    out = tmp_path / "run.gif"
    anim.animate(traj, out, fps=1, duration=2.0, progress=False, title="Figure 8 WQ|gy")
    with Image.open(out) as gif:
        rgb = np.asarray(gif.convert("RGB")).astype(int)
    dark = np.flatnonzero((rgb[:60].sum(axis=2) < 3 * 128).any(axis=1))
    assert dark.size and dark.max() - dark.min() + 1 >= 9
