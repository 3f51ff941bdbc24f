"""Kriging (DACE-style universal Kriging) behind a small estimator interface, on SMT's KRG.

The model is ``y(x) = f(x)^T beta + z(x)`` with polynomial regression ``f`` of order 0, 1 or 2
and a stationary Gaussian process ``z`` of variance ``sigma^2`` and correlation
``R(theta; x, x')``; ``beta`` is the generalised least-squares estimate and ``theta`` maximises the
concentrated likelihood (DACE Eq. 2.4-2.6 and 3.1-3.3).  The predictor interpolates the samples
and its mean squared error (DACE Eq. 3.15) is zero at them.

Inputs are scaled to the unit cube by the bounds given to :meth:`Kriging.fit` (default: the
sample range), so ``theta`` refers to the unit cube whatever the units of the inputs
(Mach, degrees).  Each output column gets its own model and hyperparameters.

References
----------
S. N. Lophaven, H. B. Nielsen, J. Søndergaard, "DACE - A Matlab Kriging Toolbox", IMM-TR-2002-12,
DTU, 2002.  J. Sacks, W. J. Welch, T. J. Mitchell, H. P. Wynn, "Design and analysis of computer
experiments", Statistical Science 4(4), 1989.  M. A. Bouhlel et al., "SMT 2.0: A surrogate
modeling toolbox with a focus on hierarchical and mixed variables Gaussian processes",
Advances in Engineering Software 188, 2024.
"""

from __future__ import annotations

import contextlib
import logging
from dataclasses import asdict, dataclass

import numpy as np

from cfd.fields import SettingsError, check_fields, setting
from saccon_fdm.surrogate.registry import correlation_option, regression_option

__all__ = [
    "KrigingSettings",
    "Kriging",
    "check_training_data",
    "regression_size",
    "regression_has_full_rank",
    "UnitCubeScaler",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class KrigingSettings:
    """Settings of a Kriging model (validated once, here).

    Parameters
    ----------
    regression : str or int
        ``"constant"``, ``"linear"``, ``"quadratic"`` (or order 0, 1, 2; DACE ``regpoly0/1/2``).
    correlation : str
        ``"gaussian"`` or ``"exponential"`` (DACE ``corrgauss``, ``correxp``); also ``"matern52"``.
    theta0 : float
        Start value of every correlation parameter (unit-cube inputs after SMT's standardising).
    theta_bounds : tuple of float
        Bounds of the likelihood search for each theta.
    n_start : int
        Multistart count of the likelihood optimiser.
    nugget : float
        Diagonal regularisation of R (relative); small keeps the model interpolating.
    optimizer : str
        SMT hyperparameter optimiser (``"TNC"``, ``"Cobyla"``, or ``"NoOp"`` to keep theta0).
    seed : int
        Seed of the multistart draws.
    blas_threads : int or None
        BLAS threads during fit and predict (default 1: the correlation matrices are small,
        and threaded BLAS on them is several times slower, worse on a loaded machine); None
        leaves the BLAS setting alone.  Needs ``threadpoolctl`` (a scikit-learn dependency).
    """

    regression: str | int = "quadratic"
    correlation: str = "gaussian"
    theta0: float = 0.1
    theta_bounds: tuple[float, float] = (1e-6, 100.0)
    n_start: int = setting(5, lo=1, integer=True)
    nugget: float = setting(2.220446049250313e-14, lo=0.0, hi=1.0, hi_open=True)
    optimizer: str = setting("TNC", choices=("TNC", "Cobyla", "NoOp"))
    seed: int = 0
    blas_threads: int | None = 1

    def __post_init__(self) -> None:
        check_fields(self, "KrigingSettings")
        if self.blas_threads is not None and (int(self.blas_threads) != self.blas_threads or self.blas_threads < 1):
            raise SettingsError(f"KrigingSettings.blas_threads = {self.blas_threads!r}: a positive integer or None")
        regression_option(self.regression)
        correlation_option(self.correlation)
        lo, hi = self.theta_bounds
        if not 0.0 < lo < hi:
            raise SettingsError(f"KrigingSettings.theta_bounds = {self.theta_bounds!r}: need 0 < low < high")
        if not lo <= self.theta0 <= hi:
            raise SettingsError(f"KrigingSettings.theta0 = {self.theta0!r}: outside theta_bounds {self.theta_bounds}")

    def as_dict(self) -> dict:
        """The settings as a JSON-ready dict."""
        d = asdict(self)
        d["theta_bounds"] = list(self.theta_bounds)
        return d

    def smt_options(self, n_dim: int, theta0: np.ndarray | None = None) -> dict:
        """Keyword options of SMT's KRG."""
        t0 = np.full(n_dim, self.theta0) if theta0 is None else np.asarray(theta0, dtype=float)
        return dict(
            poly=regression_option(self.regression), corr=correlation_option(self.correlation), theta0=list(t0),
            theta_bounds=list(self.theta_bounds), n_start=int(self.n_start), nugget=self.nugget,
            hyper_opt=self.optimizer if theta0 is None else "NoOp", seed=int(self.seed), print_global=False,
        )


def blas_limits(threads: int | None):
    """Context manager limiting BLAS threads (no-op for None or without threadpoolctl)."""
    if threads is None:
        return contextlib.nullcontext()
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - depends on the installation
        return contextlib.nullcontext()
    return threadpool_limits(limits=int(threads), user_api="blas")


def check_training_data(X, y, name: str = "fit") -> tuple[np.ndarray, np.ndarray]:
    """Validate training arrays: X (n, d) finite, y (n,) or (n, k) finite; returns 2-D copies."""
    X = np.asarray(X, dtype=float)
    y = np.asarray(y, dtype=float)
    if X.ndim == 1:
        X = X[:, None]
    if X.ndim != 2:
        raise ValueError(f"{name}: X must have shape (n, d), got {X.shape}")
    if y.ndim == 1:
        y = y[:, None]
    if y.ndim != 2 or y.shape[0] != X.shape[0]:
        raise ValueError(f"{name}: y must have shape (n,) or (n, k) with n = {X.shape[0]}, got {y.shape}")
    if not (np.all(np.isfinite(X)) and np.all(np.isfinite(y))):
        raise ValueError(f"{name}: X and y must be finite")
    if X.shape[0] < 2:
        raise ValueError(f"{name}: need at least 2 samples, got {X.shape[0]}")
    if len(np.unique(np.round(X, 12), axis=0)) != X.shape[0]:
        raise ValueError(f"{name}: X has repeated points (an interpolating model needs distinct samples)")
    return X.copy(), y.copy()


def regression_size(regression: str | int, n_dim: int) -> int:
    """Number of polynomial terms p: 1, d + 1 or (d + 1)(d + 2) / 2 (DACE Sec. 2.1)."""
    option = regression_option(regression)
    return {"constant": 1, "linear": n_dim + 1, "quadratic": (n_dim + 1) * (n_dim + 2) // 2}[option]


def _check_enough(n: int, p: int, name: str, what: str) -> None:
    if n <= p:
        raise ValueError(f"{name}: {n} samples for {what} with {p} regression terms; need more than {p} "
                         "(use a lower-order regression or more samples)")


class UnitCubeScaler:
    """Affine map of the box ``bounds`` (shape (d, 2)) onto the unit cube."""

    def __init__(self, bounds):
        b = np.asarray(bounds, dtype=float)
        if b.ndim != 2 or b.shape[1] != 2 or np.any(b[:, 1] <= b[:, 0]):
            raise ValueError(f"bounds must have shape (d, 2) with low < high, got {b.tolist()}")
        self.bounds = b

    @classmethod
    def from_data(cls, X: np.ndarray) -> "UnitCubeScaler":
        """A scaler on the bounding box of the points ``X`` (m, d); a constant column gets a unit range."""
        lo, hi = X.min(axis=0), X.max(axis=0)
        hi = np.where(hi > lo, hi, lo + 1.0)
        return cls(np.column_stack([lo, hi]))

    def __call__(self, X: np.ndarray) -> np.ndarray:
        """Points (m, d) mapped linearly to the unit cube."""
        return (X - self.bounds[:, 0]) / (self.bounds[:, 1] - self.bounds[:, 0])


def _basis(Xs: np.ndarray, regression: str | int) -> np.ndarray:
    """Polynomial regression matrix F (n, p) of DACE regpoly0/1/2 on scaled inputs."""
    option = regression_option(regression)
    cols = [np.ones(len(Xs))]
    if option in ("linear", "quadratic"):
        cols += [Xs[:, i] for i in range(Xs.shape[1])]
    if option == "quadratic":
        cols += [Xs[:, i] * Xs[:, k] for i in range(Xs.shape[1]) for k in range(i, Xs.shape[1])]
    return np.column_stack(cols)


def regression_has_full_rank(X: np.ndarray, regression: str | int, bounds=None) -> bool:
    """Whether the regression matrix F of the samples X (n, d) has full column rank.

    Structured designs can make F singular (for example the box corners plus a line of points
    at one Mach number and zero sideslip make M^2, M and beta^2 dependent in the quadratic basis).
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    scaler = UnitCubeScaler(bounds) if bounds is not None else UnitCubeScaler.from_data(X)
    F = _basis(scaler(X), regression)
    return F.shape[0] >= F.shape[1] and np.linalg.matrix_rank(F, tol=1e-10 * np.linalg.norm(F, 2)) == F.shape[1]


class _ExactPolynomial:
    """An output that the regression polynomial fits exactly (including a constant output).

    Kriging of such data degenerates (process variance 0), so the polynomial is the model and its
    MSE is 0.  Offers the two SMT prediction methods used here.
    """

    def __init__(self, coef: np.ndarray, regression):
        self.coef, self.regression = coef, regression

    @classmethod
    def try_fit(cls, Xs: np.ndarray, y: np.ndarray, regression, rtol: float = 1e-10) -> "_ExactPolynomial | None":
        F = _basis(Xs, regression)
        coef, *_ = np.linalg.lstsq(F, y, rcond=None)
        scale = max(np.max(np.abs(y)), np.finfo(float).tiny)
        if np.max(np.abs(F @ coef - y)) <= rtol * scale:
            return cls(coef, regression)
        return None

    def predict_values(self, Xs: np.ndarray) -> np.ndarray:
        return (_basis(Xs, self.regression) @ self.coef)[:, None]

    def predict_variances(self, Xs: np.ndarray) -> np.ndarray:
        return np.zeros((len(Xs), 1))


class Kriging:
    """Universal Kriging (DACE) for one or several outputs.

    Parameters
    ----------
    settings : KrigingSettings, optional
    **kwargs
        Or the fields of :class:`KrigingSettings` directly (``Kriging(regression="linear")``).

    Attributes
    ----------
    theta_ : ndarray, shape (k, d)
        Maximum-likelihood correlation parameters of each output (unit-cube inputs); a row of
        NaN marks an output the regression polynomial fits exactly (then the model is that
        polynomial, with zero MSE: Kriging of such data has zero process variance).
    n_features_in_ : int
    n_outputs_ : int
    scaler_ : UnitCubeScaler
    X_train_, y_train_ : ndarray
        The training data (original units).

    Examples
    --------
    >>> model = Kriging(regression="quadratic", correlation="gaussian").fit(X, y)  # doctest: +SKIP
    >>> mean, std = model.predict(X_new, return_std=True)                          # doctest: +SKIP
    """

    def __init__(self, settings: KrigingSettings | None = None, **kwargs):
        if settings is not None and kwargs:
            raise TypeError("Kriging: give settings or keyword arguments, not both")
        self.settings = settings if settings is not None else KrigingSettings(**kwargs)

    # -- public -----------------------------------------------------------------------------
    def fit(self, X, y, *, bounds=None, theta=None) -> "Kriging":
        """Fit the model.

        Parameters
        ----------
        X : array_like, shape (n, d)
        y : array_like, shape (n,) or (n, k)
        bounds : array_like, shape (d, 2), optional
            Box scaled onto the unit cube (default: the sample range).
        theta : array_like, shape (k, d), optional
            Keep these correlation parameters instead of maximising the likelihood (used to
            refit quickly after adding points, e.g. for leave-one-out or batch selection).

        Returns
        -------
        self
        """
        if not isinstance(self.settings, KrigingSettings):
            raise TypeError(f"Kriging.settings: expected KrigingSettings, got {type(self.settings).__name__}")
        X, Y = check_training_data(X, y, "Kriging.fit")
        _check_enough(X.shape[0], regression_size(self.settings.regression, X.shape[1]), "Kriging.fit",
                      f"'{self.settings.regression}' regression")
        self._y_1d = np.ndim(y) == 1
        self.scaler_ = UnitCubeScaler(bounds) if bounds is not None else UnitCubeScaler.from_data(X)
        if self.scaler_.bounds.shape[0] != X.shape[1]:
            raise ValueError(f"Kriging.fit: bounds for {self.scaler_.bounds.shape[0]} inputs, X has {X.shape[1]}")
        if not regression_has_full_rank(X, self.settings.regression, self.scaler_.bounds):
            raise ValueError(
                f"Kriging.fit: the '{self.settings.regression}' regression matrix of these samples is singular "
                "(the design cannot separate the polynomial terms); use a lower order or other samples"
            )
        if theta is not None:
            theta = np.atleast_2d(np.asarray(theta, dtype=float))
            if theta.shape != (Y.shape[1], X.shape[1]):
                raise ValueError(f"Kriging.fit: theta must have shape {(Y.shape[1], X.shape[1])}, got {theta.shape}")
        with blas_limits(self.settings.blas_threads):
            self._fit(self.scaler_(X), Y, theta)
        self.X_train_, self.y_train_ = X, (Y[:, 0] if self._y_1d else Y)
        self.n_features_in_, self.n_outputs_ = X.shape[1], Y.shape[1]
        return self

    def predict(self, X, return_std: bool = False):
        """Predicted mean (and standard deviation = sqrt of the DACE MSE).

        Parameters
        ----------
        X : array_like, shape (m, d)
        return_std : bool

        Returns
        -------
        mean : ndarray, shape (m,) or (m, k)
        std : ndarray, same shape (only with ``return_std``)
        """
        Xs = self._check_predict(X)
        with blas_limits(self.settings.blas_threads):
            mean = np.column_stack([m.predict_values(Xs)[:, 0] for m in self.models_])
            if not return_std:
                return mean[:, 0] if self._y_1d else mean
            var = np.column_stack([m.predict_variances(Xs)[:, 0] for m in self.models_])
        std = np.sqrt(np.clip(var, 0.0, None))
        return (mean[:, 0], std[:, 0]) if self._y_1d else (mean, std)

    def refit(self, X, y) -> "Kriging":
        """A new model of the same settings, bounds and theta on other data (no likelihood search)."""
        self._check_fitted()
        return Kriging(self.settings).fit(X, y, bounds=self.scaler_.bounds, theta=self.theta_)

    # -- private ----------------------------------------------------------------------------
    def _fit(self, Xs: np.ndarray, Y: np.ndarray, theta) -> None:
        from smt.surrogate_models import KRG

        self.models_, thetas = [], []
        for j in range(Y.shape[1]):
            exact = _ExactPolynomial.try_fit(Xs, Y[:, j], self.settings.regression)
            if exact is not None or (theta is not None and np.all(np.isnan(theta[j]))):
                # the regression alone interpolates the samples: the GP variance estimate is 0 and
                # the likelihood is infinite (SMT cannot train), so the model is that polynomial
                if exact is None:
                    raise ValueError(
                        "Kriging.fit: theta marks an exact-polynomial output but the data is not polynomial"
                    )
                self.models_.append(exact)
                thetas.append(np.full(Xs.shape[1], np.nan))
                continue
            model = KRG(**self.settings.smt_options(Xs.shape[1], None if theta is None else theta[j]))
            model.set_training_values(Xs, Y[:, j])
            model.train()
            self.models_.append(model)
            thetas.append(np.asarray(model.optimal_theta, dtype=float))
        self.theta_ = np.array(thetas)
        log.debug("Kriging fit: n=%d d=%d theta=%s", *Xs.shape, self.theta_)

    def _check_fitted(self) -> None:
        if not hasattr(self, "models_"):
            raise RuntimeError(f"{type(self).__name__}: call fit() before predict()")

    def _check_predict(self, X) -> np.ndarray:
        self._check_fitted()
        X = np.asarray(X, dtype=float)
        if X.ndim == 1:
            X = X[:, None] if self.n_features_in_ == 1 else X[None, :]
        if X.ndim != 2 or X.shape[1] != self.n_features_in_:
            raise ValueError(
                f"{type(self).__name__}.predict: X must have shape (m, {self.n_features_in_}), got {X.shape}"
            )
        if not np.all(np.isfinite(X)):
            raise ValueError(f"{type(self).__name__}.predict: X must be finite")
        return self.scaler_(X)
