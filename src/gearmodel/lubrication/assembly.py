"""The forms of the Reynolds film (:mod:`gearmodel.lubrication.reynolds`) assembled directly on
linear triangles: the same quadrature as scikit-fem's basis, the element matrices as array
products over all triangles and one scatter into a sparsity pattern built once.

scikit-fem assembles a form generically (its form functions called on arrays of quadrature
values, a COO matrix, a sort into CSR): about 0.6 ms a form on a 2300-triangle face, and a film
state needs eight forms. On P1 triangles the shape-function gradients are constant per element,
so every element matrix is a weighted sum of precomputed products and the scatter is a
``bincount`` into the fixed pattern: the result equals scikit-fem's to round-off
(``tests/gearmodel/lubrication/test_assembly.py``) at a tenth of the cost.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

__all__ = ["P1Forms", "submatrix_map"]


def submatrix_map(A, rows, cols, fmt="csr"):
    """``(B, take)``: the submatrix ``A[rows][:, cols]`` (CSR, or CSC with ``fmt="csc"``) of
    the sparsity pattern of the CSR matrix ``A`` and the positions in ``A.data`` of its
    entries, so that for any matrix with ``A``'s pattern ``B.data = M.data[take]`` (no fancy
    indexing of a sparse matrix per solve)."""
    P = sp.csr_matrix((np.arange(1, A.nnz + 1, dtype=float), A.indices, A.indptr), A.shape)
    B = P[rows][:, cols].asformat(fmt)
    B.sort_indices()
    take = B.data.astype(np.int64) - 1
    return B, take


class P1Forms:
    """The film's forms on a scikit-fem P1 ``basis`` (``ElementTriP1`` on a ``MeshTri``).

    Quadrature values are ``(E, Q)`` arrays (E triangles, Q points of the basis's rule); the
    bilinear forms return CSR matrices on one fixed pattern (:attr:`pattern`), rows the test
    functions, as scikit-fem's ``asm``; the linear forms return nodal vectors (N,).
    """

    def __init__(self, basis):
        X = np.asarray(basis.X)                                        # (2, Q) reference points
        self.phi = np.vstack([1.0 - X[0] - X[1], X[0], X[1]])          # (3, Q) P1 at the points
        self.dx = np.asarray(basis.dx)                                 # (E, Q) weights x |det J|
        tri = np.asarray(basis.element_dofs).T                         # (E, 3)
        self.tri = np.ascontiguousarray(tri)
        self.N = int(basis.N)
        # constant gradients (E, 3, 2) of the three shape functions
        self.grad = np.stack([np.asarray(basis.basis[i][0].grad)[:, :, 0].T for i in range(3)],
                             axis=1)
        self.gg = np.einsum("eid,ejd->eij", self.grad, self.grad)      # (E, 3, 3)
        key = (tri[:, :, None] * self.N + tri[:, None, :]).ravel()
        uniq, self._slot = np.unique(key, return_inverse=True)
        indptr = np.zeros(self.N + 1, dtype=np.int64)
        np.add.at(indptr, uniq // self.N + 1, 1)
        self._indptr = np.cumsum(indptr)
        self._indices = (uniq % self.N).astype(np.int32)
        self.pattern = self._matrix(np.ones(len(key)))
        # element vector entries (E * 3) -> nodes: the scatter of several vectors at once
        E = len(tri)
        self._scatter = sp.csr_matrix((np.ones(3 * E), (tri.ravel(), np.arange(3 * E))),
                                      shape=(self.N, 3 * E))

    def interpolate(self, nodal):
        """Quadrature values (E, Q) of the nodal field ``nodal`` (N,), or (k, E, Q) of k
        fields (k, N)."""
        return np.asarray(nodal, dtype=float)[..., self.tri] @ self.phi

    def _matrix(self, element):
        data = np.bincount(self._slot, weights=np.ravel(element), minlength=len(self._indices))
        return sp.csr_matrix((data, self._indices, self._indptr), shape=(self.N, self.N))

    def _vector(self, element):
        return np.bincount(self.tri.ravel(), weights=np.ravel(element), minlength=self.N)

    def diffusion(self, c):
        """``int c grad(u).grad(v) dA`` for the coefficient ``c`` (E, Q)."""
        return self._matrix(np.sum(self.dx * c, axis=1)[:, None, None] * self.gg)

    def advection(self, a, ux, uy):
        """``int a (u / 2) (ux dv/dx + uy dv/dy) dA`` (row: the test function ``v``)."""
        mx = (0.5 * self.dx * a * ux) @ self.phi.T                    # (E, 3) over trial j
        my = (0.5 * self.dx * a * uy) @ self.phi.T
        g = self.grad
        return self._matrix(g[:, :, 0, None] * mx[:, None, :] + g[:, :, 1, None] * my[:, None, :])

    def flux(self, ax, ay):
        """``int (ax dv/dx + ay dv/dy) dA`` for quadrature values ``ax``, ``ay`` (E, Q), or
        (k, E, Q) for k vectors at once (then (k, N))."""
        sx = np.sum(self.dx * ax, axis=-1)
        sy = np.sum(self.dx * ay, axis=-1)
        el = self.grad[:, :, 0] * sx[..., None] + self.grad[:, :, 1] * sy[..., None]
        if el.ndim == 2:
            return self._vector(el)
        return (self._scatter @ el.reshape(len(el), -1).T).T

    def source(self, s):
        """``int s v dA`` for the quadrature values ``s`` (E, Q)."""
        return self._vector((self.dx * s) @ self.phi.T)

    def integral(self, f):
        """``int f dA`` of the quadrature values ``f`` (E, Q)."""
        return float(np.sum(self.dx * f))
