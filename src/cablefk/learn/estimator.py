"""scikit-learn's estimator protocol for a regressor, without importing scikit-learn.

Importing ``sklearn.base`` costs about 1.4 s here (it pulls in scipy.stats and pandas),
and every pipeline job and CLI call that loads an FK model used to pay it only to make
:class:`cablefk.learn.lolimot.LoLiMoTRegressor` a subclass of ``BaseEstimator``. The
protocol scikit-learn relies on is small and duck-typed: ``get_params`` / ``set_params``
(``clone``, grid search), ``__sklearn_tags__`` (``is_regressor``, the estimator checks),
``score`` (R^2) and a ``repr`` of the changed parameters. :class:`RegressorBase` gives
exactly that; scikit-learn itself is imported only where its code runs: input validation
in ``fit`` / ``predict`` (:func:`validate_data`), the tags, ``score`` and the not-fitted
error. ``tests/test_lolimot.py`` runs scikit-learn's full estimator check suite on it.
"""

from __future__ import annotations

import inspect
from typing import Any


def validate_data(estimator: Any, *args: Any, **kwargs: Any) -> Any:
    """``sklearn.utils.validation.validate_data``, imported on first use."""
    from sklearn.utils.validation import validate_data as _validate

    return _validate(estimator, *args, **kwargs)


def check_is_fitted(estimator: Any, attribute: str = "n_features_in_") -> None:
    """Raise scikit-learn's ``NotFittedError`` unless ``estimator`` has ``attribute``.

    The check is one ``hasattr``; scikit-learn is imported only to raise its error (a
    subclass of ``ValueError`` and ``AttributeError``), so callers catching it still work.
    """
    if not hasattr(estimator, attribute):
        from sklearn.exceptions import NotFittedError

        raise NotFittedError(f"This {type(estimator).__name__} instance is not fitted yet. "
                             "Call 'fit' with appropriate arguments before using this "
                             "estimator.")


class RegressorBase:
    """The parts of ``RegressorMixin`` + ``BaseEstimator`` that scikit-learn calls.

    Parameters are the keyword arguments of the subclass's ``__init__``, stored unchanged
    as attributes of the same name (scikit-learn's convention).
    """

    @classmethod
    def _param_names(cls) -> list[str]:
        sig = inspect.signature(cls.__init__)
        names = [p.name for p in sig.parameters.values()
                 if p.name != "self" and p.kind == p.POSITIONAL_OR_KEYWORD]
        if any(p.kind == p.VAR_POSITIONAL for p in sig.parameters.values()):
            raise TypeError(f"{cls.__name__}: estimators take no *args")
        return sorted(names)

    def get_params(self, deep: bool = True) -> dict[str, Any]:
        """The constructor parameters, by name (``deep``: nested estimators' too)."""
        out: dict[str, Any] = {}
        for name in self._param_names():
            value = getattr(self, name)
            if deep and hasattr(value, "get_params") and not isinstance(value, type):
                out.update((f"{name}__{k}", v) for k, v in value.get_params().items())
            out[name] = value
        return out

    def set_params(self, **params: Any) -> RegressorBase:
        """Set constructor parameters by name; an unknown name is a ``ValueError``."""
        valid = self._param_names()
        for key, value in params.items():
            if key not in valid:
                raise ValueError(f"Invalid parameter {key!r} for estimator {self}. "
                                 f"Valid parameters are: {valid!r}.")
            setattr(self, key, value)
        return self

    def __repr__(self) -> str:
        defaults = {p.name: p.default
                    for p in inspect.signature(type(self).__init__).parameters.values()}
        changed = [f"{k}={v!r}" for k, v in self.get_params(deep=False).items()
                   if not (v is defaults.get(k) or _equal(v, defaults.get(k)))]
        return f"{type(self).__name__}({', '.join(changed)})"

    def __sklearn_tags__(self):
        """A regressor's tags: a target is required; NaN inputs are refused."""
        from sklearn.utils import InputTags, RegressorTags, Tags, TargetTags

        return Tags(estimator_type="regressor", target_tags=TargetTags(required=True),
                    transformer_tags=None, regressor_tags=RegressorTags(),
                    input_tags=InputTags(allow_nan=False))

    def score(self, X: Any, y: Any, sample_weight: Any = None) -> float:
        """Coefficient of determination R^2 of ``predict(X)`` against ``y``."""
        from sklearn.metrics import r2_score

        return float(r2_score(y, self.predict(X), sample_weight=sample_weight))


def _equal(a: Any, b: Any) -> bool:
    try:
        return bool(a == b)
    except (TypeError, ValueError):  # arrays and other types without a scalar ==
        return False
