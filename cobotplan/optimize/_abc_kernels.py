"""Compiled bookkeeping of one ABC phase: Deb's rules over a batch of candidates."""
from cobotplan._jit import njit


@njit(cache=True)
def deb_better(f_a, v_a, f_b, v_b):
    if v_a == 0.0 and v_b == 0.0:
        return f_a < f_b
    if v_a == 0.0 or v_b == 0.0:
        return v_a == 0.0
    return v_a < v_b


@njit(cache=True)
def greedy_select(X, f, v, trials, src, cand, f_cand, v_cand, best_x, best_fv):
    """Candidate r replaces source src[r] if Deb-better (in order, so repeats see updates).

    best_x and best_fv = [fun, violation] hold the best ever and are updated in place.
    """
    for r in range(src.shape[0]):
        i = src[r]
        fc, vc = f_cand[r], v_cand[r]
        if deb_better(fc, vc, f[i], v[i]):
            X[i, :] = cand[r, :]
            f[i], v[i], trials[i] = fc, vc, 0
            if deb_better(fc, vc, best_fv[0], best_fv[1]):
                best_x[:] = cand[r, :]
                best_fv[0], best_fv[1] = fc, vc
        else:
            trials[i] += 1
