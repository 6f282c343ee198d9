"""Geometry of a kinematic chain (issue 19): the local connection over the shape plane, its
curvature (the "height functions") and the displacement of a gait per cycle.

For a chain with two prescribed joints a < b the body velocity xi = (v1, v2, omega) of
platform 1 (its point s = 0, in its own axes) is xi = -A(phi) phi' with phi = (phi_a, phi_b)
(:meth:`rollerracer.model.chain.ChainModel.local_connection`).  Since xi = g^-1 g' on SE(2),
the net motion of one cycle is, to second order in the size of the gait (Hatton & Choset,
IJRR 30 (2011); the Magnus expansion of g' = g xi), the area integral over the region the
gait encloses (counter-clockwise in the (phi_a, phi_b) plane) of the curvature

    F = d(-A) + [A_a, A_b] = -(dA_b/dphi_a - dA_a/dphi_b) + [A_a, A_b],

[., .] the commutator of se(2) (the columns A_a, A_b as body velocities).  The component F_3
(rotation) has no bracket term.  Here F comes from central differences of the connection,
the area integral from a star-shaped parametrisation of the region around the gait's centre
(Gauss-Legendre along the rays, the periodic trapezoid rule along the gait), and the exact
displacement from a run of the chain over one period (:func:`simulate_chain`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..chain import Chain
from ..engines.chain import simulate_chain
from ..errors import InvalidParameterError
from ..model.chain import ChainModel
from ..numerics.quadrature import gauss_legendre_on

__all__ = ["connection", "curvature", "gait_curve", "GaitDisplacement", "gait_displacement"]

#: the step of the central differences of the connection (rad)
DIFFERENCE_STEP = 1e-5


def _model(chain: Chain | ChainModel) -> ChainModel:
    model = chain if isinstance(chain, ChainModel) else ChainModel(chain)
    if len(model.chain.prescribed_joints) != 2 or model.n_free_velocities != 0:
        raise InvalidParameterError(
            "the geometry of the shape plane belongs to a kinematic chain (two prescribed "
            f"joints, no torque-driven rotor); this one has prescribed joints "
            f"{model.chain.prescribed_joints} and {model.n_free_velocities} free velocities")
    return model


def _angles(model: ChainModel, a: float, b: float) -> np.ndarray:
    angles = np.zeros(model.chain.n_platforms - 1)
    first, second = model.chain.prescribed_joints
    angles[first - 1], angles[second - 1] = a, b
    return angles


def connection(chain: Chain | ChainModel, phi_a, phi_b) -> np.ndarray:
    """The local connection on a grid of the shape plane.

    Parameters
    ----------
    chain
        A kinematic chain (or its :class:`~rollerracer.model.chain.ChainModel`); its joints
        that are not prescribed held at 0.
    phi_a, phi_b
        The angles of the two prescribed joints, arrays of one shape.

    Returns
    -------
    numpy.ndarray
        Shape ``phi_a.shape + (3, 2)``: A(phi); NaN where the constraints degenerate.

    Raises
    ------
    InvalidParameterError
        The chain is not kinematic.
    """
    model = _model(chain)
    phi_a, phi_b = np.broadcast_arrays(np.asarray(phi_a, float), np.asarray(phi_b, float))
    out = np.full(phi_a.shape + (3, 2), np.nan)
    for index in np.ndindex(phi_a.shape):
        try:
            with np.errstate(all="ignore"):
                value = model.local_connection(_angles(model, phi_a[index], phi_b[index]))
        except np.linalg.LinAlgError:
            continue
        if np.all(np.isfinite(value)):
            out[index] = value
    return out


def _bracket(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """[u, w] of se(2) for body velocities (vx, vy, omega) (the commutator of their
    matrices [[0, -omega, vx], [omega, 0, vy], [0, 0, 0]]), vectorised over leading axes."""
    vx = -u[..., 2] * w[..., 1] + w[..., 2] * u[..., 1]
    vy = u[..., 2] * w[..., 0] - w[..., 2] * u[..., 0]
    return np.stack([vx, vy, np.zeros_like(vx)], axis=-1)


def curvature(chain: Chain | ChainModel, phi_a, phi_b,
              step: float = DIFFERENCE_STEP) -> np.ndarray:
    """The curvature F = d(-A) + [A_a, A_b] of the connection (see the module): the height
    functions, shape ``phi_a.shape + (3,)`` (x, y, theta components); NaN near a singular
    shape."""
    model = _model(chain)
    phi_a, phi_b = np.broadcast_arrays(np.asarray(phi_a, float), np.asarray(phi_b, float))
    A = connection(model, phi_a, phi_b)
    dAb_da = (connection(model, phi_a + step, phi_b)[..., 1]
              - connection(model, phi_a - step, phi_b)[..., 1]) / (2 * step)
    dAa_db = (connection(model, phi_a, phi_b + step)[..., 0]
              - connection(model, phi_a, phi_b - step)[..., 0]) / (2 * step)
    return -(dAb_da - dAa_db) + _bracket(A[..., 0], A[..., 1])


def gait_curve(chain: Chain, samples: int = 256) -> tuple[np.ndarray, np.ndarray, float]:
    """The gait of a kinematic chain as a closed curve of the shape plane: (phi_a(t),
    phi_b(t)) at ``samples`` times of one period [0, T) and the period T.

    Raises
    ------
    InvalidParameterError
        The chain is not kinematic, or its two prescribed gaits have different periods.
    """
    model = _model(chain)
    a, b = (model.chain.joints[j - 1].control for j in model.chain.prescribed_joints)
    period = float(a.period)
    if not np.isclose(float(b.period), period, rtol=1e-12, atol=0.0):
        raise InvalidParameterError(
            f"the two prescribed gaits must share a period, got {period!r} and {b.period!r}")
    t = np.linspace(0.0, period, samples, endpoint=False)
    return np.asarray(a.phi(t), float), np.asarray(b.phi(t), float), period


@dataclass(frozen=True)
class GaitDisplacement:
    """The net motion of one gait cycle, from rest at the origin (platform 1's frame).

    Attributes
    ----------
    exact
        (x, y, theta) after one period, from the run of the chain.
    area_integral
        The area integral of the curvature over the region the gait encloses (the
        second-order estimate of ``exact``).
    area
        The signed area of the gait in the shape plane (> 0 counter-clockwise).
    """

    exact: tuple[float, float, float]
    area_integral: tuple[float, float, float]
    area: float

    def as_dict(self) -> dict[str, object]:
        """JSON-ready values."""
        return {"exact": list(self.exact), "area_integral": list(self.area_integral),
                "area": self.area}


def gait_displacement(chain: Chain, *, samples: int = 128, radial: int = 16,
                      rtol: float = 1e-11, atol: float = 1e-13) -> GaitDisplacement:
    """The displacement per cycle of the chain's gait, exact and by the area integral.

    Parameters
    ----------
    chain
        A kinematic chain whose two prescribed gaits share a period.
    samples
        Points of the gait along the period (the trapezoid rule, spectral for a smooth
        periodic gait).
    radial
        Gauss-Legendre nodes along each ray from the gait's centre.
    rtol, atol
        Tolerances of the run.

    Returns
    -------
    GaitDisplacement
        The exact displacement and its area-integral estimate.

    Raises
    ------
    InvalidParameterError
        The chain is not kinematic or its gaits differ in period.
    """
    pa, pb, period = gait_curve(chain, samples)
    centre = np.array([pa.mean(), pb.mean()])
    omega = 2 * np.pi / period
    # the derivative of the periodic samples (spectral): FFT differentiation
    k = np.fft.fftfreq(samples, d=1.0 / samples)
    da = np.real(np.fft.ifft(1j * k * omega * np.fft.fft(pa)))
    db = np.real(np.fft.ifft(1j * k * omega * np.fft.fft(pb)))
    ra, rb = pa - centre[0], pb - centre[1]
    jac = ra * db - rb * da               # (gamma - c) x gamma' : the area swept per time
    nodes, weights = gauss_legendre_on(radial, 0.0, 1.0)
    rho = np.asarray(nodes)[:, None]
    F = curvature(chain, centre[0] + rho * ra, centre[1] + rho * rb)     # (radial, samples, 3)
    if not np.all(np.isfinite(F)):
        raise InvalidParameterError("the region the gait encloses meets a singular shape")
    dt = period / samples
    integral = (np.asarray(weights)[:, None, None] * rho[..., None] * F
                * jac[None, :, None]).sum(axis=(0, 1)) * dt
    area = float(0.5 * jac.sum() * dt)
    run = simulate_chain(chain, period, samples=2, rtol=rtol, atol=atol)
    exact = (float(run["x"][-1]), float(run["y"][-1]), float(run["psi"][-1]))
    return GaitDisplacement(exact, tuple(float(v) for v in integral), area)
