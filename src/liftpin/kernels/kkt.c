/* A linear solver for IPOPT's KKT systems with few variables and many inequality rows, behind the MA27 interface
 * that IPOPT loads from a library at run time (options linear_solver = "ma27", hsllib = this library).
 *
 * IPOPT's augmented system has, for every inequality row i, a slack s_i and a multiplier y_i that form a 2x2
 * block [S_i, -1; -1, -d_i] coupled to the rest only through y_i's row of the constraint Jacobian (c_i). Each
 * such pair is eliminated exactly (a 2x2 pivot, stable whatever S_i is), which adds (B_i^-1)_yy c_i c_i^T to the
 * remaining block: the variables and the equality multipliers, a small dense symmetric matrix M factored by
 * LAPACK's Bunch-Kaufman LDL^T (dsytrf, OpenBLAS of casadi's wheel). The inertia IPOPT needs is the sum of the
 * pairs' (one positive, one negative eigenvalue each when det B_i < 0) and M's (Sylvester's law of inertia). A
 * factorization costs sum_i nnz(c_i)^2 + dim(M)^3/3 flops, where MUMPS' multifrontal factorization of the same
 * matrix spent about ten times as long on these systems (tests/test_kkt.py; docs/performance.md).
 *
 * The structure is found from the pattern alone (ma27ad): a pair is a node with exactly one off-diagonal entry,
 * whose partner's other neighbours are all in the dense block. A pattern without pairs is simply factored dense.
 * Everything the solve needs is written into the arrays IPOPT passes (A, IW), so the library keeps no state.
 * Every loop runs in a fixed order: the result does not depend on anything but the matrix.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef int fint; /* IPOPT's ipfint: Fortran INTEGER (32 bit in casadi's build) */

extern void dsytrf_(const char* uplo, const fint* n, double* a, const fint* lda, fint* ipiv, double* work,
                    const fint* lwork, fint* info);
extern void dsytrs_(const char* uplo, const fint* n, const fint* nrhs, const double* a, const fint* lda,
                    const fint* ipiv, double* b, const fint* ldb, fint* info);

/* IKEEP (3N integers, kept by IPOPT from the analysis to every factorization):
 *   IKEEP[v]       : 0 dense, 1 first of a pair (the slack: one off-diagonal entry), 2 second (the multiplier)
 *   IKEEP[N + v]   : dense: position in M; pair node: pair index
 *   IKEEP[2N + v]  : pair node: the partner; dense: -1
 * IW (integers) after a factorization:
 *   [0] nd, [1] np, [2] NZ (where the factor starts in A), [3] 0 or the number of singular pivots,
 *   [4 .. 4+nd) dense nodes, then np x (s, y), then np+1 c offsets, then the c positions in M, then ipiv [nd].
 * A (doubles) after a factorization: [0 .. NZ) untouched input, then M [nd x nd] (column-major, lower),
 *   then np x (B_ss, B_sy, B_yy, det), then the c values. */

#define KKT_MAGIC 71522

static fint* build_adjacency(fint n, fint nz, const fint* irn, const fint* icn, fint** deg_out) {
  /* off-diagonal degree of every node (an entry (i, j), i != j, counted once per end; duplicates counted) */
  fint* deg = (fint*)calloc((size_t)n, sizeof(fint));
  fint k;
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    if (i != j && i >= 0 && j >= 0 && i < n && j < n) { deg[i]++; deg[j]++; }
  }
  *deg_out = deg;
  return deg;
}

void ma27id_(fint* icntl, double* cntl) {
  int i;
  for (i = 0; i < 30; i++) icntl[i] = 0;
  for (i = 0; i < 5; i++) cntl[i] = 0.;
  cntl[0] = 1e-8;
}
void ma27id(fint* icntl, double* cntl) { ma27id_(icntl, cntl); }

/* Analysis: classify the nodes (IKEEP) and recommend the workspace sizes (INFO[4]: doubles, INFO[5]: integers). */
void ma27ad_(const fint* N, const fint* NZ, const fint* irn, const fint* icn, fint* iw, const fint* liw,
             fint* ikeep, fint* iw1, fint* nsteps, fint* iflag, fint* icntl, double* cntl, fint* info,
             double* ops) {
  fint n = *N, nz = *NZ, k, v;
  fint* deg;
  fint *nbr, nd = 0, np = 0;
  long long cnnz = 0;
  (void)iw; (void)liw; (void)iw1; (void)iflag; (void)icntl; (void)cntl;
  memset(info, 0, 20 * sizeof(fint));
  for (k = 0; k < nz; k++) {
    if (irn[k] < 1 || irn[k] > n || icn[k] < 1 || icn[k] > n) { info[0] = 1; info[1] = k + 1; return; }
  }
  build_adjacency(n, nz, irn, icn, &deg);
  /* the one neighbour of every degree-1 node */
  nbr = (fint*)malloc((size_t)n * sizeof(fint));
  for (v = 0; v < n; v++) nbr[v] = -1;
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    if (i == j) continue;
    if (deg[i] == 1) nbr[i] = j;
    if (deg[j] == 1) nbr[j] = i;
  }
  for (v = 0; v < n; v++) { ikeep[v] = 0; ikeep[n + v] = -1; ikeep[2 * n + v] = -1; }
  for (v = 0; v < n; v++) {
    fint y = nbr[v];
    if (deg[v] != 1 || y < 0 || ikeep[y] != 0 || ikeep[v] != 0) continue;
    if (deg[y] == 1 && (nbr[y] != v || y < v)) continue;  /* an isolated pair: taken once, from its first node */
    ikeep[v] = 1; ikeep[y] = 2; ikeep[2 * n + v] = y; ikeep[2 * n + y] = v;
  }
  /* a multiplier's other neighbours must all be dense; otherwise its pair is dense too */
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1, t;
    if (i == j) continue;
    for (t = 0; t < 2; t++) {
      fint a = t ? j : i, b = t ? i : j;
      if (ikeep[a] == 2 && ikeep[2 * n + a] != b && ikeep[b] != 0) {
        fint s = ikeep[2 * n + a], s2 = ikeep[2 * n + b];
        ikeep[a] = ikeep[s] = 0; ikeep[2 * n + a] = ikeep[2 * n + s] = -1;
        if (s2 >= 0) { ikeep[b] = ikeep[s2] = 0; ikeep[2 * n + b] = ikeep[2 * n + s2] = -1; }
      }
    }
  }
  for (v = 0; v < n; v++) {
    if (ikeep[v] == 0) ikeep[n + v] = nd++;
    else if (ikeep[v] == 1) { ikeep[n + v] = np; ikeep[n + ikeep[2 * n + v]] = np; np++; }
  }
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    if (i != j && ((ikeep[i] == 2 && ikeep[j] == 0) || (ikeep[j] == 2 && ikeep[i] == 0))) cnnz++;
  }
  free(deg); free(nbr);
  *nsteps = 1;
  info[0] = 0;
  /* doubles: input + M + pair data + c values + a workspace for dsytrf; integers: see the layout above */
  info[4] = (fint)(nz + (long long)nd * nd + 4LL * np + cnnz + 64LL * (nd + 1) + 16);
  info[5] = (fint)(4 + nd + 2LL * np + np + 1 + cnnz + nd + 16);
  *ops = (double)cnnz * 50. + (double)nd * nd * nd / 3.;
}
void ma27ad(const fint* N, const fint* NZ, const fint* irn, const fint* icn, fint* iw, const fint* liw,
            fint* ikeep, fint* iw1, fint* nsteps, fint* iflag, fint* icntl, double* cntl, fint* info, double* ops) {
  ma27ad_(N, NZ, irn, icn, iw, liw, ikeep, iw1, nsteps, iflag, icntl, cntl, info, ops);
}

/* Factorization of the values A[0 .. NZ) (see the file comment). INFO[0]: 0, -3/-4 with INFO[1] the integers /
 * doubles needed, 3 singular (INFO[1] = rank); INFO[14]: negative eigenvalues. */
void ma27bd_(const fint* N, const fint* NZ, const fint* irn, const fint* icn, double* A, const fint* LA, fint* iw,
             const fint* LIW, const fint* ikeep, const fint* nsteps, fint* maxfrt, fint* iw1, fint* icntl,
             double* cntl, fint* info) {
  fint n = *N, nz = *NZ, k, v, p;
  fint nd = 0, np = 0, neg = 0, singular = 0;
  long long cnnz = 0, need_a, need_i, lwork;
  double *M, *pair, *cval;
  fint *dnodes, *pairs, *coff, *cpos, *ipiv, *cfill;
  fint lapack_info = 0, ndf, lw;
  (void)nsteps; (void)iw1; (void)icntl; (void)cntl;
  memset(info, 0, 20 * sizeof(fint));
  for (v = 0; v < n; v++) {
    if (ikeep[v] == 0) nd++;
    else if (ikeep[v] == 1) np++;
  }
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    if (i != j && ((ikeep[i] == 2 && ikeep[j] == 0) || (ikeep[j] == 2 && ikeep[i] == 0))) cnnz++;
  }
  lwork = 64LL * (nd + 1);
  need_a = nz + (long long)nd * nd + 4LL * np + cnnz + lwork;
  need_i = 4 + nd + 2LL * np + np + 1 + cnnz + nd;
  if (need_i > *LIW) { info[0] = -3; info[1] = (fint)need_i; return; }
  if (need_a > *LA) { info[0] = -4; info[1] = (fint)need_a; return; }
  M = A + nz;
  pair = M + (long long)nd * nd;
  cval = pair + 4LL * np;
  iw[0] = nd; iw[1] = np; iw[2] = nz; iw[3] = 0;
  dnodes = iw + 4;
  pairs = dnodes + nd;
  coff = pairs + 2 * np;
  cpos = coff + np + 1;
  ipiv = cpos + cnnz;
  for (v = 0; v < n; v++) {
    if (ikeep[v] == 0) dnodes[ikeep[n + v]] = v;
    else if (ikeep[v] == 1) { p = ikeep[n + v]; pairs[2 * p] = v; pairs[2 * p + 1] = ikeep[2 * n + v]; }
  }
  for (p = 0; p <= np; p++) coff[p] = 0;
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    if (i == j) continue;
    if (ikeep[i] == 2 && ikeep[j] == 0) coff[ikeep[n + i] + 1]++;
    else if (ikeep[j] == 2 && ikeep[i] == 0) coff[ikeep[n + j] + 1]++;
  }
  for (p = 0; p < np; p++) coff[p + 1] += coff[p];
  memset(M, 0, sizeof(double) * (size_t)nd * nd);
  for (p = 0; p < 4 * np; p++) pair[p] = 0.;
  cfill = (fint*)malloc(sizeof(fint) * (size_t)(np + 1));
  for (p = 0; p < np; p++) cfill[p] = coff[p];
  /* scatter the values, in input order (duplicates summed) */
  for (k = 0; k < nz; k++) {
    fint i = irn[k] - 1, j = icn[k] - 1;
    double a = A[k];
    if (ikeep[i] == 0 && ikeep[j] == 0) {
      fint di = ikeep[n + i], dj = ikeep[n + j];
      if (di >= dj) M[(long long)dj * nd + di] += a; else M[(long long)di * nd + dj] += a;
    } else if (i == j) {
      p = ikeep[n + i];
      pair[4 * p + (ikeep[i] == 1 ? 0 : 2)] += a;
    } else if (ikeep[i] != 0 && ikeep[j] != 0) {  /* the pair's own coupling (s, y) */
      pair[4 * ikeep[n + i] + 1] += a;
    } else {  /* a multiplier's coupling to a dense node */
      fint y = ikeep[i] == 2 ? i : j, d = ikeep[i] == 2 ? j : i;
      p = ikeep[n + y];
      cpos[cfill[p]] = ikeep[n + d];
      cval[cfill[p]] = a;
      cfill[p]++;
    }
  }
  free(cfill);
  /* each pair's coupling in increasing position (insertion sort: a row holds at most a few hundred entries) */
  for (p = 0; p < np; p++) {
    fint a, b;
    for (a = coff[p] + 1; a < coff[p + 1]; a++) {
      fint key = cpos[a];
      double val = cval[a];
      for (b = a - 1; b >= coff[p] && cpos[b] > key; b--) { cpos[b + 1] = cpos[b]; cval[b + 1] = cval[b]; }
      cpos[b + 1] = key;
      cval[b + 1] = val;
    }
  }
  /* eliminate every pair: M -= (B^-1)_yy c c^T with (B^-1)_yy = B_ss / det B (lower triangle, column by
   * column) */
  for (p = 0; p < np; p++) {
    double bss = pair[4 * p], bsy = pair[4 * p + 1], byy = pair[4 * p + 2];
    double det = bss * byy - bsy * bsy, w;
    fint a, b;
    pair[4 * p + 3] = det;
    if (det == 0. || !isfinite(det)) { singular++; continue; }
    if (det < 0) neg += 1;
    else if (bss + byy < 0) neg += 2;
    w = bss / det;
    for (b = coff[p]; b < coff[p + 1]; b++) {
      double* col = M + (long long)cpos[b] * nd;
      double wb = w * cval[b];
      for (a = b; a < coff[p + 1]; a++) col[cpos[a]] -= wb * cval[a];
    }
  }
  /* the dense block: Bunch-Kaufman LDL^T of its lower triangle */
  ndf = nd;
  lw = (fint)lwork;
  if (nd > 0 && !singular) {
    double* work = cval + cnnz;
    dsytrf_("L", &ndf, M, &ndf, ipiv, work, &lw, &lapack_info);
    if (lapack_info < 0) { info[0] = -5; info[1] = lapack_info; return; }
    if (lapack_info > 0) singular++;
    /* inertia of D: a 1x1 block by its sign; a 2x2 block (ipiv[k] = ipiv[k+1] < 0) by its determinant */
    for (k = 0; k < nd && !singular; k++) {
      if (ipiv[k] > 0) {
        if (M[(long long)k * nd + k] < 0) neg++;
      } else {
        double d11 = M[(long long)k * nd + k], d21 = M[(long long)k * nd + k + 1];
        double d22 = M[(long long)(k + 1) * nd + k + 1];
        double det2 = d11 * d22 - d21 * d21;
        if (det2 < 0) neg += 1;
        else if (d11 + d22 < 0) neg += 2;
        k++;
      }
    }
  }
  *maxfrt = nd > 0 ? nd : 1;
  info[14] = neg;
  iw[3] = singular;
  if (singular) { info[0] = 3; info[1] = n - singular; }
}
void ma27bd(const fint* N, const fint* NZ, const fint* irn, const fint* icn, double* A, const fint* LA, fint* iw,
            const fint* LIW, const fint* ikeep, const fint* nsteps, fint* maxfrt, fint* iw1, fint* icntl,
            double* cntl, fint* info) {
  ma27bd_(N, NZ, irn, icn, A, LA, iw, LIW, ikeep, nsteps, maxfrt, iw1, icntl, cntl, info);
}

/* Solve with the factors of ma27bd; RHS [N] is overwritten by the solution. */
void ma27cd_(const fint* N, const double* A, const fint* LA, const fint* iw, const fint* LIW, double* W,
             const fint* maxfrt, double* rhs, fint* iw1, const fint* nsteps, fint* icntl, fint* info) {
  fint nd = iw[0], np = iw[1], nz = iw[2], p, a, one = 1, lapack_info = 0, ndf = nd;
  const fint *dnodes = iw + 4, *pairs = dnodes + nd, *coff = pairs + 2 * np, *cpos = coff + np + 1;
  const fint* ipiv = cpos + coff[np];
  const double *M = A + nz, *pair = M + (long long)nd * nd, *cval = pair + 4LL * np;
  double* u = W;  /* maxfrt >= nd doubles */
  fint k;
  (void)N; (void)LA; (void)LIW; (void)iw1; (void)nsteps; (void)icntl; (void)info; (void)maxfrt;
  for (k = 0; k < nd; k++) u[k] = rhs[dnodes[k]];
  /* u_D = r_D - sum_p c_p ((B^-1)_ys r_s + (B^-1)_yy r_y) */
  for (p = 0; p < np; p++) {
    double bss = pair[4 * p], bsy = pair[4 * p + 1], det = pair[4 * p + 3];
    double rs = rhs[pairs[2 * p]], ry = rhs[pairs[2 * p + 1]];
    double ty = (-bsy * rs + bss * ry) / det;
    for (a = coff[p]; a < coff[p + 1]; a++) u[cpos[a]] -= cval[a] * ty;
  }
  if (nd > 0) dsytrs_("L", &ndf, &one, M, &ndf, ipiv, u, &ndf, &lapack_info);
  for (k = 0; k < nd; k++) rhs[dnodes[k]] = u[k];
  /* [u_s; u_y] = B^-1 [r_s; r_y - c^T u_D] */
  for (p = 0; p < np; p++) {
    double bss = pair[4 * p], bsy = pair[4 * p + 1], byy = pair[4 * p + 2], det = pair[4 * p + 3];
    fint s = pairs[2 * p], y = pairs[2 * p + 1];
    double rs = rhs[s], ry = rhs[y];
    for (a = coff[p]; a < coff[p + 1]; a++) ry -= cval[a] * u[cpos[a]];
    rhs[s] = (byy * rs - bsy * ry) / det;
    rhs[y] = (-bsy * rs + bss * ry) / det;
  }
}
void ma27cd(const fint* N, const double* A, const fint* LA, const fint* iw, const fint* LIW, double* W,
            const fint* maxfrt, double* rhs, fint* iw1, const fint* nsteps, fint* icntl, fint* info) {
  ma27cd_(N, A, LA, iw, LIW, W, maxfrt, rhs, iw1, nsteps, icntl, info);
}
