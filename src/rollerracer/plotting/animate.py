"""Top-down animation of the Roller Racer: both platforms, their wheel pairs and the hinge.

Each frame shows platform 1 as the segment P-C1, platform 2 as P-C2, each wheel pair as a short
thick bar across its centre C1 or C2 (from one wheel contact to the other: half-width b1 or b2,
or 0.3 c1, 0.3 c2 when the wheel track is not given, b = 0), the hinge P as a dot, the trail
of P so far, and the time and v1 as text. When the whole path fits in a frame a few racer
lengths wide, the view is fixed; otherwise it follows the racer whenever it nears the edge.

GIF files are written with Pillow, MP4 files with the ffmpeg binary shipped by the
``imageio-ffmpeg`` package (``pip install 'rollerracer[video]'``). Frames are taken at evenly
spaced times of the run (positions interpolated linearly between the samples of the
trajectory, so sample it finely enough); their number is ``fps * duration``. Files are
written atomically; a progress bar goes to stderr.
"""

from __future__ import annotations

import sys
import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InvalidParameterError, OutputError, RollerRacerError
from ..geometry import points
from ..io import atomic_path, check_writable

if TYPE_CHECKING:
    from ..trajectory import Trajectory

__all__ = [
    "SUFFIXES",
    "VideoBackendError",
    "AnimationResult",
    "frame_times",
    "animate",
]

#: File types :func:`animate` writes.
SUFFIXES = (".gif", ".mp4")
#: Default length of the animation in seconds and frames per second.
DEFAULT_DURATION = 10.0
DEFAULT_FPS = 15
#: A static view is used when the path fits in this many racer lengths.
STATIC_VIEW_LENGTHS = 12.0
#: Half-width of the following view, in racer lengths (c1 + c2).
FOLLOW_HALF_WIDTH = 3.0
#: At most this many points of the trail are drawn.
MAX_TRAIL_POINTS = 20_000


class VideoBackendError(RollerRacerError, ImportError):
    """The MP4 writer needs the optional package imageio-ffmpeg."""


@dataclass(frozen=True)
class AnimationResult:
    """What :func:`animate` wrote: the file, its number of frames and frames per second."""

    path: Path
    frames: int
    fps: int
    times: np.ndarray


def frame_times(traj: Trajectory, fps: int = DEFAULT_FPS, duration: float = DEFAULT_DURATION):
    """The times of the frames: ``round(fps * duration)`` evenly spaced over the run."""
    if isinstance(fps, bool) or not isinstance(fps, (int, np.integer)) or fps < 1:
        raise InvalidParameterError(f"fps must be an integer >= 1, got {fps!r}")
    if not (np.isfinite(duration) and duration > 0):
        raise InvalidParameterError(f"duration must be a number > 0, got {duration!r}")
    count = max(2, int(round(fps * duration)))
    return np.linspace(float(traj.t[0]), float(traj.t[-1]), count)


def _check_output(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix not in SUFFIXES:
        raise OutputError(
            f"cannot write {str(path)!r}: unknown animation type {suffix or '(none)'!r}; "
            "use .gif or .mp4"
        )
    check_writable(path)
    if suffix == ".mp4":
        _ffmpeg()
    return suffix


def _ffmpeg():
    try:
        import imageio_ffmpeg
    except ImportError:
        raise VideoBackendError(
            "writing MP4 needs the package imageio-ffmpeg: pip install 'rollerracer[video]' "
            "(or write a .gif)"
        ) from None
    return imageio_ffmpeg


class _View:
    """The visible window: fixed around the whole path, or following the racer."""

    def __init__(self, x: np.ndarray, y: np.ndarray, length: float) -> None:
        span = max(np.ptp(x), np.ptp(y))
        self.follow = span > STATIC_VIEW_LENGTHS * length
        if self.follow:
            self.half = FOLLOW_HALF_WIDTH * length
            self.centre = np.array([x[0], y[0]], dtype=float)
        else:
            self.half = 0.5 * span + 1.2 * length
            self.centre = np.array([(x.min() + x.max()) / 2, (y.min() + y.max()) / 2])

    def update(self, p: np.ndarray) -> tuple[float, float, float, float]:
        if self.follow:
            # keep P inside the inner 70 % of the frame, moving the view only when needed
            margin = 0.7 * self.half
            offset = p - self.centre
            excess = np.sign(offset) * np.maximum(np.abs(offset) - margin, 0.0)
            self.centre = self.centre + excess
        cx, cy = self.centre
        return cx - self.half, cx + self.half, cy - self.half, cy + self.half


def animate(
    traj: Trajectory,
    out: str | Path,
    *,
    fps: int = DEFAULT_FPS,
    duration: float = DEFAULT_DURATION,
    progress: bool = True,
    size_px: int = 480,
    title: str | None = None,
) -> AnimationResult:
    """Write a top-down animation of ``traj`` to ``out`` (``.gif`` or ``.mp4``).

    Args:
        traj: the run; frames are interpolated from its samples.
        out: destination file; the type follows the suffix.
        fps: frames per second of the animation.
        duration: length of the animation in seconds (the whole run is shown in that time).
        progress: show a progress bar on stderr.
        size_px: width and height of a frame in pixels (a multiple of 16 suits MP4).
        title: a line of text above the view (e.g. the preset).

    Raises:
        OutputError: unknown suffix or the file cannot be written.
        VideoBackendError: MP4 asked for without imageio-ffmpeg installed.
        InvalidParameterError: bad fps or duration.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from tqdm import tqdm

    from .figures import STYLE

    out = Path(out)
    suffix = _check_output(out)
    times = frame_times(traj, fps, duration)
    p = traj.params
    b1 = p.b1 if p.b1 > 0 else 0.3 * p.c1
    b2 = p.b2 if p.b2 > 0 else 0.3 * p.c2
    t_all = np.asarray(traj.t)

    def at(column):
        return np.interp(times, t_all, np.asarray(getattr(traj, column)))

    x, y, psi, phi, v1 = (at(c) for c in ("x", "y", "psi", "phi", "v1"))
    pts = points(x, y, psi, phi, p.c1, p.c2, b1, b2)
    stride = max(1, len(t_all) // MAX_TRAIL_POINTS)
    trail_t, trail_x, trail_y = t_all[::stride], traj.x[::stride], traj.y[::stride]

    dpi = 80
    fig = Figure(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.11, 0.09, 0.86, 0.82))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.grid(True, **STYLE["grid"])
    if title:
        # wrapped so a long description fits the small animation frame
        fig.suptitle(textwrap.fill(title, 70), fontsize=8, y=0.99)
    (trail,) = ax.plot([], [], color="0.55", linewidth=0.7)
    (body1,) = ax.plot([], [], color="tab:blue", linewidth=2.5, solid_capstyle="round",
                      label="platform 1 (P-C1)")  # fmt: skip
    (body2,) = ax.plot([], [], color="tab:orange", linewidth=2.5, solid_capstyle="round",
                      label="platform 2 (P-C2)")  # fmt: skip
    ax.legend(loc="upper right", fontsize=7, framealpha=0.8)
    (wheels1,) = ax.plot([], [], color="black", linewidth=5, solid_capstyle="butt")
    (wheels2,) = ax.plot([], [], color="black", linewidth=5, solid_capstyle="butt")
    (hinge,) = ax.plot([], [], "o", color="tab:red", markersize=5, zorder=5)
    box = {"facecolor": "white", "alpha": 0.8, "lw": 0}
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=9,
                    family="monospace", bbox=box)  # fmt: skip
    view = _View(np.asarray(traj.x), np.asarray(traj.y), p.c1 + p.c2)

    def draw(i: int) -> np.ndarray:
        P, C1, C2 = pts.P[i], pts.C1[i], pts.C2[i]
        upto = np.searchsorted(trail_t, times[i], side="right")
        trail.set_data(np.r_[trail_x[:upto], P[0]], np.r_[trail_y[:upto], P[1]])
        body1.set_data([P[0], C1[0]], [P[1], C1[1]])
        body2.set_data([P[0], C2[0]], [P[1], C2[1]])
        wheels1.set_data([pts.R11[i, 0], pts.R12[i, 0]], [pts.R11[i, 1], pts.R12[i, 1]])
        wheels2.set_data([pts.R21[i, 0], pts.R22[i, 0]], [pts.R21[i, 1], pts.R22[i, 1]])
        hinge.set_data([P[0]], [P[1]])
        label.set_text(f"t  = {times[i]:8.2f}\nv1 = {v1[i]:8.3f}")
        x0, x1, y0, y1 = view.update(P)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    bar = tqdm(total=len(times), desc=f"animating {out.name}", unit="frame",
               file=sys.stderr, disable=not progress, leave=False)  # fmt: skip
    try:
        with atomic_path(out) as tmp:
            if suffix == ".gif":
                _write_gif(tmp, draw, len(times), fps, bar)
            else:
                _write_mp4(tmp, draw, len(times), fps, bar, size_px)
    finally:
        bar.close()
    return AnimationResult(path=out, frames=len(times), fps=int(fps), times=times)


def _write_gif(tmp: Path, draw, count: int, fps: int, bar) -> None:
    from PIL import Image

    frames = []
    for i in range(count):
        frames.append(Image.fromarray(draw(i)).quantize(colors=64, dither=Image.Dither.NONE))
        bar.update()
    frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                   duration=int(round(1000 / fps)), loop=0, optimize=False)  # fmt: skip


def _write_mp4(tmp: Path, draw, count: int, fps: int, bar, size_px: int) -> None:
    imageio_ffmpeg = _ffmpeg()
    writer = imageio_ffmpeg.write_frames(
        str(tmp), (size_px, size_px), fps=fps, macro_block_size=16,
        output_params=["-f", "mp4"], ffmpeg_log_level="error",
    )  # fmt: skip
    writer.send(None)
    try:
        for i in range(count):
            writer.send(np.ascontiguousarray(draw(i)))
            bar.update()
    finally:
        writer.close()
