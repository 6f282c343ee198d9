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
written atomically.

Colours: a GIF frame holds at most 256 colours. One palette is computed once, from the most
frequent colours of the first, middle and last frames, and every frame is mapped onto it (no
dithering) and written with it as the file's only colour table, so a colour never changes
from one frame to the next.

Progress goes to stderr (:mod:`rollerracer.progress`): a tqdm bar on a terminal; otherwise (a
log file, CI) one plain line per frame written, never carriage returns.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .._validate import integer_at_least
from ..errors import InvalidParameterError, OutputError, RollerRacerError
from ..geometry import points
from ..io import atomic_path, check_writable
from ..progress import Progress
from .chain import PLATFORM_COLOURS, run_points
from .figures import STYLE

if TYPE_CHECKING:
    from ..engines.chain import ChainRun
    from ..trajectory import Trajectory

__all__ = [
    "SUFFIXES",
    "MAX_SIZE_PX",
    "MAX_FRAMES",
    "MAX_GIF_PIXELS",
    "VideoBackendError",
    "AnimationResult",
    "frame_times",
    "frame_count",
    "check_request",
    "animate",
    "animate_chain",
    "shared_palette",
    "to_palette",
]

#: File types :func:`animate` writes.
SUFFIXES = (".gif", ".mp4")
#: Default length of the animation in seconds and frames per second.
DEFAULT_DURATION = 10.0
DEFAULT_FPS = 15
#: A static view is used when the path fits in this many racer lengths.
STATIC_VIEW_LENGTHS = 8.0
#: Half-width of the following view, in racer lengths (c1 + c2).
FOLLOW_HALF_WIDTH = 2.5
#: The following view moves when P leaves this central fraction of its half-width.
FOLLOW_MARGIN = 0.5
#: At most this many points of the trail are drawn.
MAX_TRAIL_POINTS = 20_000
#: Size of a frame in inches: the pixel size sets the dpi, so text scales with the frame.
FRAME_INCHES = 4.8
#: The largest width and height of a frame in pixels (the drawing canvas of 4096 x 4096 takes
#: 64 MiB; a frame of 100000 pixels would take 40 GB).
MAX_SIZE_PX = 4096
#: The most frames of an animation (about 1.9 hours at 15 fps).
MAX_FRAMES = 100_000
#: The most pixels of all the frames of a GIF together: they are held in memory (one byte
#: each) until the file is written.
MAX_GIF_PIXELS = 2_000_000_000
#: Colours of the shared GIF palette (a GIF allows 256).
GIF_COLOURS = 256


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
    return np.linspace(float(traj.t[0]), float(traj.t[-1]), frame_count(fps, duration))


def frame_count(fps: int = DEFAULT_FPS, duration: float = DEFAULT_DURATION) -> int:
    """``max(2, round(fps * duration))``, within :data:`MAX_FRAMES`."""
    integer_at_least("fps", fps, 1)
    if not (np.isfinite(duration) and duration > 0):
        raise InvalidParameterError(f"duration must be a number > 0, got {duration!r}")
    frames = float(fps) * float(duration)  # a float: it may overflow to inf, not raise
    if not frames < MAX_FRAMES + 0.5:  # round(frames) <= MAX_FRAMES, inf included
        raise InvalidParameterError(
            f"fps x duration = {fps} x {duration!r} is {frames:.10g} frames, more than the "
            f"budget MAX_FRAMES = {MAX_FRAMES}; give fewer frames per second or a shorter "
            "duration")
    return max(2, int(round(frames)))


def check_request(out: str | Path, fps: int = DEFAULT_FPS,
                  duration: float = DEFAULT_DURATION, size_px: int = 480) -> str:
    """Refuse, before any run, what :func:`animate` would refuse; return the file type.

    Raises:
        InvalidParameterError: bad fps, duration or size_px, or more than a budget
            (:data:`MAX_SIZE_PX`, :data:`MAX_FRAMES`, :data:`MAX_GIF_PIXELS`).
        OutputError, VideoBackendError: as :func:`animate`.
    """
    if isinstance(size_px, bool) or not isinstance(size_px, (int, np.integer)) or \
            not 1 <= size_px <= MAX_SIZE_PX:
        raise InvalidParameterError(f"size_px must be an integer from 1 to MAX_SIZE_PX = "
                                    f"{MAX_SIZE_PX} (pixels), got {size_px!r}")  # fmt: skip
    count = frame_count(fps, duration)
    suffix = _check_output(Path(out))
    if suffix == ".gif" and count * size_px**2 > MAX_GIF_PIXELS:
        raise InvalidParameterError(
            f"{count} frames of {size_px} x {size_px} pixels are {count * size_px**2:.3g} "
            f"pixels, more than the budget MAX_GIF_PIXELS = {MAX_GIF_PIXELS:.3g} that a GIF "
            "holds in memory; give fewer or smaller frames, or write .mp4")
    return suffix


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
            # keep P inside the central part of the frame, moving the view only when needed
            margin = FOLLOW_MARGIN * self.half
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
        progress: report progress on stderr (a bar on a terminal, else a line per frame).
        size_px: width and height of a frame in pixels (a multiple of 16 suits MP4).
        title: a line of text above the view (e.g. the preset).

    Raises:
        OutputError: unknown suffix or the file cannot be written.
        VideoBackendError: MP4 asked for without imageio-ffmpeg installed.
        InvalidParameterError: bad fps, duration or size_px, or more than a budget
            (:data:`MAX_SIZE_PX`, :data:`MAX_FRAMES`, :data:`MAX_GIF_PIXELS`).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure


    out = Path(out)
    suffix = check_request(out, fps, duration, size_px)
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

    fig = Figure(figsize=(FRAME_INCHES, FRAME_INCHES), dpi=size_px / FRAME_INCHES)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.13, 0.1, 0.83, 0.76) if title else (0.13, 0.1, 0.83, 0.86))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x", fontsize=10)
    ax.set_ylabel("y", fontsize=10)
    ax.tick_params(labelsize=9)
    ax.grid(True, **STYLE["grid"])
    if title:
        # wrapped so a long description fits the animation frame
        fig.suptitle(textwrap.fill(title, 56), fontsize=9, y=0.985, va="top")
    (trail,) = ax.plot([], [], color="0.55", linewidth=0.8)
    (body1,) = ax.plot([], [], color="tab:blue", linewidth=3.5, solid_capstyle="round",
                      label="platform 1 (P-C1)")  # fmt: skip
    (body2,) = ax.plot([], [], color="tab:orange", linewidth=3.5, solid_capstyle="round",
                      label="platform 2 (P-C2)")  # fmt: skip
    ax.legend(loc="upper right", fontsize=8, framealpha=0.85)
    (wheels1,) = ax.plot([], [], color="black", linewidth=6, solid_capstyle="butt")
    (wheels2,) = ax.plot([], [], color="black", linewidth=6, solid_capstyle="butt")
    (hinge,) = ax.plot([], [], "o", color="tab:red", markersize=6, zorder=5)
    box = {"facecolor": "white", "alpha": 0.85, "lw": 0}
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=10,
                    family="monospace", bbox=box)  # fmt: skip
    view = _View(np.asarray(traj.x), np.asarray(traj.y), p.c1 + p.c2)
    # the view of every frame, computed first so that any frame can be drawn on its own
    limits = [view.update(pts.P[i]) for i in range(len(times))]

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
        x0, x1, y0, y1 = limits[i]
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    return _encode(out, suffix, draw, times, fps, size_px, progress)


def animate_chain(
    run: ChainRun,
    out: str | Path,
    *,
    fps: int = DEFAULT_FPS,
    duration: float = DEFAULT_DURATION,
    progress: bool = True,
    size_px: int = 480,
    title: str | None = None,
) -> AnimationResult:
    """Write a top-down animation of a chain's run (issue 19) to ``out``, in the style of
    :func:`animate`: every platform as a bar in its colour, the wheel pairs across, the
    joints as red dots, each rotor as a spoke turning with its angle chi, the trail of the
    point s = 0 of platform 1, the time and v1.

    Parameters
    ----------
    run
        A :class:`~rollerracer.engines.chain.ChainRun`; frames are interpolated from its
        samples.
    out
        Destination, ``.gif`` or ``.mp4``.
    fps, duration, progress, size_px, title
        As for :func:`animate`.

    Returns
    -------
    AnimationResult
        The file, its frames and fps.

    Raises
    ------
    OutputError
        Unknown suffix or the file cannot be written.
    VideoBackendError
        MP4 asked for without imageio-ffmpeg installed.
    InvalidParameterError
        Bad fps, duration or size_px, or more than a budget.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    out = Path(out)
    suffix = check_request(out, fps, duration, size_px)
    times = frame_times(run, fps, duration)
    chain = run.chain
    pts = run_points(run, times)
    v1 = np.interp(times, run.t, run["v1"])
    chi = [np.interp(times, run.t, run[f"chi{r}"]) for r in range(1, len(chain.rotors) + 1)]
    extent = [(min(v for v in (p.front, p.rear, p.wheel, p.com) if v is not None),
               max(v for v in (p.front, p.rear, p.wheel, p.com) if v is not None))
              for p in chain.platforms]
    length = max(sum(hi - lo for lo, hi in extent), 1e-3)
    tracks = [p.track if p.track > 0 else 0.15 * max(hi - lo, length / 4)
              for p, (lo, hi) in zip(chain.platforms, extent, strict=True)]
    t_all = np.asarray(run.t)
    stride = max(1, len(t_all) // MAX_TRAIL_POINTS)
    trail_t, trail_x, trail_y = t_all[::stride], run["x"][::stride], run["y"][::stride]

    fig = Figure(figsize=(FRAME_INCHES, FRAME_INCHES), dpi=size_px / FRAME_INCHES)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_axes((0.13, 0.1, 0.83, 0.76) if title else (0.13, 0.1, 0.83, 0.86))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x", fontsize=10)
    ax.set_ylabel("y", fontsize=10)
    ax.tick_params(labelsize=9)
    ax.grid(True, **STYLE["grid"])
    if title:
        fig.suptitle(textwrap.fill(title, 56), fontsize=9, y=0.985, va="top")
    (trail,) = ax.plot([], [], color="0.55", linewidth=0.8)
    bodies, wheels = [], []
    for i in range(chain.n_platforms):
        (body,) = ax.plot([], [], color=PLATFORM_COLOURS[i % len(PLATFORM_COLOURS)],
                          linewidth=3.5, solid_capstyle="round", label=f"platform {i + 1}")
        (pair,) = ax.plot([], [], color="black", linewidth=6, solid_capstyle="butt")
        bodies.append(body)
        wheels.append(pair)
    spokes = [ax.plot([], [], color="tab:red", linewidth=1.5)[0] for _ in chain.rotors]
    ax.legend(loc="upper right", fontsize=8, framealpha=0.85)
    (joints,) = ax.plot([], [], "o", color="tab:red", markersize=6, zorder=5)
    box = {"facecolor": "white", "alpha": 0.85, "lw": 0}
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=10,
                    family="monospace", bbox=box)  # fmt: skip
    every = run_points(run)
    view = _View(every.origin[..., 0].ravel(), every.origin[..., 1].ravel(), length)
    limits = [view.update(pts.origin[i, 0]) for i in range(len(times))]

    def draw(i: int) -> np.ndarray:
        upto = np.searchsorted(trail_t, times[i], side="right")
        origin = pts.origin[i, 0]
        trail.set_data(np.r_[trail_x[:upto], origin[0]], np.r_[trail_y[:upto], origin[1]])
        for k, (lo, hi) in enumerate(extent):
            th = pts.heading[i, k]
            tau = np.array([np.cos(th), np.sin(th)])
            normal = np.array([-tau[1], tau[0]])
            a, b = pts.origin[i, k] + lo * tau, pts.origin[i, k] + hi * tau
            bodies[k].set_data([a[0], b[0]], [a[1], b[1]])
            left, right = pts.wheel[i, k] + tracks[k] * normal, \
                pts.wheel[i, k] - tracks[k] * normal
            wheels[k].set_data([left[0], right[0]], [left[1], right[1]])
        for r, rotor in enumerate(chain.rotors):
            k = rotor.platform - 1
            angle = pts.heading[i, k] + chi[r][i]
            centre = pts.com[i, k]
            tip = centre + 0.8 * tracks[k] * np.array([np.cos(angle), np.sin(angle)])
            spokes[r].set_data([2 * centre[0] - tip[0], tip[0]], [2 * centre[1] - tip[1],
                                                                   tip[1]])
        joints.set_data(pts.joints[i, :, 0], pts.joints[i, :, 1])
        label.set_text(f"t  = {times[i]:8.2f}\nv1 = {v1[i]:8.3f}")
        x0, x1, y0, y1 = limits[i]
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        canvas.draw()
        return np.asarray(canvas.buffer_rgba())[..., :3].copy()

    return _encode(out, suffix, draw, times, fps, size_px, progress)


def shared_palette(samples: list[np.ndarray], colours: int = GIF_COLOURS) -> np.ndarray:
    """One palette for every frame: the most frequent exact colours of some sample frames.

    Background, lines and text come first, so flat colours are reproduced exactly; rarer
    anti-aliasing shades map to their nearest palette colour (:func:`to_palette`).
    Returns an ``(n, 3)`` uint8 array, n <= ``colours``.
    """
    pixels = np.concatenate([s.reshape(-1, 3) for s in samples])
    unique, counts = np.unique(pixels, axis=0, return_counts=True)
    return unique[np.argsort(-counts, kind="stable")[:colours]].astype(np.uint8)


def to_palette(rgb: np.ndarray, palette: np.ndarray):
    """The frame ``rgb`` as a Pillow "P" image on ``palette``, each pixel mapped to the
    nearest palette colour (exactly: Pillow's own mapping uses a coarse colour cache)."""
    from PIL import Image

    unique, inverse = np.unique(rgb.reshape(-1, 3), axis=0, return_inverse=True)
    distance = ((unique[:, None, :].astype(np.int32) - palette[None, :, :]) ** 2).sum(axis=2)
    index = np.argmin(distance, axis=1).astype(np.uint8)[inverse.ravel()]
    image = Image.frombytes("P", (rgb.shape[1], rgb.shape[0]), index.tobytes())
    image.putpalette(palette.tobytes())
    return image


def _write_gif(tmp: Path, draw, count: int, fps: int, bar) -> None:

    palette = shared_palette([draw(i) for i in sorted({0, count // 2, count - 1})])
    frames = []
    for i in range(count):
        frames.append(to_palette(draw(i), palette))
        bar.update()
    # the palette passed to save() becomes the global colour table and no frame gets a local
    # one (Pillow writes local tables otherwise)
    frames[0].save(tmp, format="GIF", save_all=True, append_images=frames[1:],
                   duration=int(round(1000 / fps)), loop=0, optimize=False,
                   palette=palette.tobytes())  # fmt: skip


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


def _encode(out, suffix: str, draw, times, fps, size_px, progress: bool) -> AnimationResult:
    """Write the frames ``draw(i)`` to ``out`` (GIF or MP4, atomically) with a progress bar:
    the one encoder of the racer's and the chain's animations."""
    bar = Progress(f"animating {out.name}", len(times), enabled=progress, unit="frame",
                   leave=False)  # fmt: skip
    try:
        with atomic_path(out) as tmp:
            if suffix == ".gif":
                _write_gif(tmp, draw, len(times), fps, bar)
            else:
                _write_mp4(tmp, draw, len(times), fps, bar, size_px)
    finally:
        bar.close()
    return AnimationResult(path=out, frames=len(times), fps=int(fps), times=times)
