"""Natural frequencies of a continuous Bernoulli-Euler girder by finite
elements, written apart from the program (src/core/girder.c solves the exact
span equations instead): cubic Hermite elements with their consistent mass,
NE of them a span, rigid supports as w = 0 or elastic ones as a spring k on
w, free rotation everywhere.  Its error for the first modes falls as h^4
(1e-8 relative at 40 elements a span for the modes below 50 Hz here).

usage: girder_fe.py EI[N*m^2] m[kg/m] k[N/m or rigid] L1 L2 ... -> the lowest
20 frequencies in Hz, one a line (needs numpy and scipy)."""
import sys

import numpy as np
import scipy.linalg as sl

NE, MODES = 40, 20


def frequencies(spans, ei, m, k):
    xs = [0.0]
    for length in spans:
        xs += [xs[-1] + length * (i + 1) / NE for i in range(NE)]
    n = len(xs)
    K = np.zeros((2 * n, 2 * n))
    M = np.zeros((2 * n, 2 * n))
    for e in range(n - 1):
        h = xs[e + 1] - xs[e]
        ke = ei / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                   [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
        me = m * h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                     [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        d = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]
        K[np.ix_(d, d)] += ke
        M[np.ix_(d, d)] += me
    keep = list(range(2 * n))
    for j in range(len(spans) + 1):
        w = 2 * j * NE
        if k is None:
            keep.remove(w)
        else:
            K[w, w] += k
    K = K[np.ix_(keep, keep)]
    M = M[np.ix_(keep, keep)]
    w2 = sl.eigh(K, M, eigvals_only=True, subset_by_index=[0, MODES - 1])
    return np.sqrt(w2) / (2 * np.pi)


ei, m = float(sys.argv[1]), float(sys.argv[2])
k = None if sys.argv[3] == "rigid" else float(sys.argv[3])
for f in frequencies([float(a) for a in sys.argv[4:]], ei, m, k):
    print("%.12g" % f)
