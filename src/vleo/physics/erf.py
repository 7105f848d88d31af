"""The error function, bit for bit as `scipy.special.erf` computes it, without importing scipy.

Why: the injection's one-sided flux (docs/design.md, injection) needs erf of an array, and
`scipy.special` was the heaviest import left on a DSMC job's road to its first particle (~0.3 s CPU of
~1.5 s). `math.erf` (the C library's) differs from scipy's in the last bits, and those bits set the
injected flux, hence every DSMC number; the same seed must keep giving the same numbers.

scipy evaluates real erf with Cephes' rational approximations (S. L. Moshier, ndtr.c): erf(x) =
x T(x^2)/U(x^2) for |x| <= 1, else 1 - erfc(|x|), with erfc(x) = exp(-x^2) P(x)/Q(x) below 8 and
exp(-x^2) R(x)/S(x) above. The published coefficients are below; each polynomial is evaluated by
Horner's rule in Cephes' order (`polevl`, and `p1evl` for a leading coefficient of 1), and exp is the
C library's, as in scipy, so the roundings are the same. tests/physics/test_erf.py compares against scipy
on ~10^6 arguments across all branches and asserts equal bits."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_T = np.array([9.60497373987051638749e0, 9.00260197203842689217e1, 2.23200534594684319226e3,
               7.00332514112805075473e3, 5.55923013010394962768e4])
_U = np.array([3.35617141647503099647e1, 5.21357949780152679795e2, 4.59432382970980127987e3,
               2.26290000613890934246e4, 4.92673942608635921086e4])
_P = np.array([2.46196981473530512524e-10, 5.64189564831068821977e-1, 7.46321056442269912687e0,
               4.86371970985681366614e1, 1.96520832956077098242e2, 5.26445194995477358631e2,
               9.34528527171957607540e2, 1.02755188689515710272e3, 5.57535335369399327526e2])
_Q = np.array([1.32281951154744992508e1, 8.67072140885989742329e1, 3.54937778887819891062e2,
               9.75708501743205489753e2, 1.82390916687909736289e3, 2.24633760818710981792e3,
               1.65666309194161350182e3, 5.57535340817727675546e2])
_R = np.array([5.64189583547755073984e-1, 1.27536670759978104416e0, 5.01905042251180477414e0,
               6.16021097993053585195e0, 7.40974269950448939160e0, 2.97886665372100240670e0])
_S = np.array([2.26052863220117276590e0, 9.39603524938001434673e0, 1.20489539808096656605e1,
               1.70814450747565897222e1, 9.60896809063285878198e0, 3.36907645100081516050e0])
_MAXLOG = 7.09782712893383996843e2  # ln(DBL_MAX): exp(-x^2) underflows beyond it


@njit(cache=True)
def _polevl(x, coef):
    y = coef[0]
    for i in range(1, coef.shape[0]):
        y = y * x + coef[i]
    return y


@njit(cache=True)
def _p1evl(x, coef):
    y = x + coef[0]
    for i in range(1, coef.shape[0]):
        y = y * x + coef[i]
    return y


@njit(cache=True)
def _erfc_pos(x, P, Q, R, S):
    """erfc(x) for x >= 1 (Cephes' branch; x < 1 never reaches it here)."""
    z = -x * x
    if z < -_MAXLOG:
        return 0.0
    z = math.exp(z)
    if x < 8.0:
        p = _polevl(x, P)
        q = _p1evl(x, Q)
    else:
        p = _polevl(x, R)
        q = _p1evl(x, S)
    return (z * p) / q


@njit(cache=True)
def _erf_array(x, out, T, U, P, Q, R, S):
    for i in range(x.shape[0]):
        v = x[i]
        if v != v:
            out[i] = v
            continue
        sign = 1.0
        if v < 0.0:
            sign = -1.0
            v = -v
        if v > 1.0:
            out[i] = sign * (1.0 - _erfc_pos(v, P, Q, R, S))
        else:
            z = v * v
            out[i] = sign * (v * _polevl(z, T) / _p1evl(z, U))


def erf(x):
    """Error function of a real scalar or array (float64), equal in every bit to `scipy.special.erf`."""
    arr = np.asarray(x, dtype=np.float64)
    flat = np.ascontiguousarray(arr).reshape(-1)
    out = np.empty_like(flat)
    _erf_array(flat, out, _T, _U, _P, _Q, _R, _S)
    return out.reshape(arr.shape)[()]  # a numpy float for a scalar, as scipy returns
