/* liftpin's native kernels: a batched evaluator of CasADi SX instruction tapes, and the sparse chain rule that
 * assembles per-node derivatives into the derivatives of the NLP.
 *
 * Built once per machine by liftpin.kernels.native (the system C compiler, cached by the digest of this file)
 * and called through ctypes. Every loop runs in a fixed order, one IEEE operation per statement (no fused
 * multiply-add can be formed), so the results do not depend on thread counts or BLAS kernels, and the tape
 * evaluator gives the same bits as CasADi's own SX virtual machine (tests/test_kernels.py).
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

/* CasADi's operation codes (casadi/core/calculus.hpp; liftpin.kernels.tape checks them against the installed
 * CasADi before a tape is used). */
enum {
  OP_ASSIGN = 0, OP_ADD = 1, OP_SUB = 2, OP_MUL = 3, OP_DIV = 4, OP_NEG = 5, OP_EXP = 6, OP_LOG = 7, OP_POW = 8,
  OP_CONSTPOW = 9, OP_SQRT = 10, OP_SQ = 11, OP_TWICE = 12, OP_SIN = 13, OP_COS = 14, OP_TAN = 15, OP_ASIN = 16,
  OP_ACOS = 17, OP_ATAN = 18, OP_LT = 19, OP_LE = 20, OP_EQ = 21, OP_NE = 22, OP_NOT = 23, OP_AND = 24,
  OP_OR = 25, OP_FLOOR = 26, OP_CEIL = 27, OP_FMOD = 28, OP_FABS = 29, OP_SIGN = 30, OP_COPYSIGN = 31,
  OP_IF_ELSE_ZERO = 32, OP_ERF = 33, OP_FMIN = 34, OP_FMAX = 35, OP_INV = 36, OP_SINH = 37, OP_COSH = 38,
  OP_TANH = 39, OP_ASINH = 40, OP_ACOSH = 41, OP_ATANH = 42, OP_ATAN2 = 43, OP_CONST = 44, OP_INPUT = 45,
  OP_OUTPUT = 46, OP_LOG1P = 93, OP_EXPM1 = 94, OP_HYPOT = 95
};

int lp_abi_version(void) { return 7; }

/* Evaluate a tape at the points k0 .. k1-1 of m.
 *
 * Instruction i is (op[i], a[i], b[i], o[i]): w[o] = op(w[a], w[b]); OP_CONST: w[o] = consts[a];
 * OP_INPUT: w[o] = in[a]; OP_OUTPUT: out[b] = w[a]. Every register, input and output entry is a row of m
 * values (the points contiguous): w [n_reg x m], in [n_in x m], out [n_out x m]. Returns the first unknown
 * operation code plus one, or 0. */
static int tape_range(int64_t n_instr, const uint8_t* op, const int32_t* a, const int32_t* b, const int32_t* o,
                      const double* consts, int64_t m, int64_t k0, int64_t k1, const double* in, double* out,
                      double* w) {
  int64_t i = -1, k;
  double* r = w;
  const double *x = w, *y = w;
#if defined(__GNUC__)
  /* threaded dispatch (labels as values): each handler jumps to the next one itself, which branch predictors
   * follow better than one switch */
  static void* table[256];
  static int ready = 0;
  if (!ready) {
    for (k = 0; k < 256; k++) table[k] = &&unknown;
    table[OP_ASSIGN] = &&L_ASSIGN; table[OP_ADD] = &&L_ADD; table[OP_SUB] = &&L_SUB; table[OP_MUL] = &&L_MUL;
    table[OP_DIV] = &&L_DIV; table[OP_NEG] = &&L_NEG; table[OP_EXP] = &&L_EXP; table[OP_LOG] = &&L_LOG;
    table[OP_POW] = &&L_POW; table[OP_CONSTPOW] = &&L_POW; table[OP_SQRT] = &&L_SQRT; table[OP_SQ] = &&L_SQ;
    table[OP_TWICE] = &&L_TWICE; table[OP_SIN] = &&L_SIN; table[OP_COS] = &&L_COS; table[OP_TAN] = &&L_TAN;
    table[OP_ASIN] = &&L_ASIN; table[OP_ACOS] = &&L_ACOS; table[OP_ATAN] = &&L_ATAN; table[OP_LT] = &&L_LT;
    table[OP_LE] = &&L_LE; table[OP_EQ] = &&L_EQ; table[OP_NE] = &&L_NE; table[OP_NOT] = &&L_NOT;
    table[OP_AND] = &&L_AND; table[OP_OR] = &&L_OR; table[OP_FLOOR] = &&L_FLOOR; table[OP_CEIL] = &&L_CEIL;
    table[OP_FMOD] = &&L_FMOD; table[OP_FABS] = &&L_FABS; table[OP_SIGN] = &&L_SIGN;
    table[OP_COPYSIGN] = &&L_COPYSIGN; table[OP_IF_ELSE_ZERO] = &&L_IF_ELSE_ZERO; table[OP_ERF] = &&L_ERF;
    table[OP_FMIN] = &&L_FMIN; table[OP_FMAX] = &&L_FMAX; table[OP_INV] = &&L_INV; table[OP_SINH] = &&L_SINH;
    table[OP_COSH] = &&L_COSH; table[OP_TANH] = &&L_TANH; table[OP_ASINH] = &&L_ASINH;
    table[OP_ACOSH] = &&L_ACOSH; table[OP_ATANH] = &&L_ATANH; table[OP_ATAN2] = &&L_ATAN2;
    table[OP_CONST] = &&L_CONST; table[OP_INPUT] = &&L_INPUT; table[OP_OUTPUT] = &&L_OUTPUT;
    table[OP_LOG1P] = &&L_LOG1P; table[OP_EXPM1] = &&L_EXPM1; table[OP_HYPOT] = &&L_HYPOT;
    ready = 1;
  }
  if (n_instr <= 0 || k1 <= k0) return 0;
#define CASE(name) L_##name
#define NEXT                                                                              \
  if (++i >= n_instr) return 0;                                                           \
  r = w + (int64_t)o[i] * m; x = w + (int64_t)a[i] * m; y = w + (int64_t)b[i] * m;      \
  goto *table[op[i]]
#define OPL(expr) for (k = k0; k < k1; k++) { expr; } NEXT
  NEXT;
#else
#define CASE(name) case OP_##name
#define OPL(expr) for (k = k0; k < k1; k++) { expr; } break
  for (i = 0; i < n_instr; i++) {
    r = w + (int64_t)o[i] * m; x = w + (int64_t)a[i] * m; y = w + (int64_t)b[i] * m;
    switch (op[i]) {
    case OP_CONSTPOW:
#endif
  CASE(POW): OPL(r[k] = pow(x[k], y[k]));
  CASE(ASSIGN): OPL(r[k] = x[k]);
  CASE(ADD): OPL(r[k] = x[k] + y[k]);
  CASE(SUB): OPL(r[k] = x[k] - y[k]);
  CASE(MUL): OPL(r[k] = x[k] * y[k]);
  CASE(DIV): OPL(r[k] = x[k] / y[k]);
  CASE(NEG): OPL(r[k] = -x[k]);
  CASE(EXP): OPL(r[k] = exp(x[k]));
  CASE(LOG): OPL(r[k] = log(x[k]));
  CASE(SQRT): OPL(r[k] = sqrt(x[k]));
  CASE(SQ): OPL(r[k] = x[k] * x[k]);
  CASE(TWICE): OPL(r[k] = 2. * x[k]);
  CASE(SIN): OPL(r[k] = sin(x[k]));
  CASE(COS): OPL(r[k] = cos(x[k]));
  CASE(TAN): OPL(r[k] = tan(x[k]));
  CASE(ASIN): OPL(r[k] = asin(x[k]));
  CASE(ACOS): OPL(r[k] = acos(x[k]));
  CASE(ATAN): OPL(r[k] = atan(x[k]));
  CASE(LT): OPL(r[k] = x[k] < y[k]);
  CASE(LE): OPL(r[k] = x[k] <= y[k]);
  CASE(EQ): OPL(r[k] = x[k] == y[k]);
  CASE(NE): OPL(r[k] = x[k] != y[k]);
  CASE(NOT): OPL(r[k] = !x[k]);
  CASE(AND): OPL(r[k] = x[k] && y[k]);
  CASE(OR): OPL(r[k] = x[k] || y[k]);
  CASE(FLOOR): OPL(r[k] = floor(x[k]));
  CASE(CEIL): OPL(r[k] = ceil(x[k]));
  CASE(FMOD): OPL(r[k] = fmod(x[k], y[k]));
  CASE(FABS): OPL(r[k] = fabs(x[k]));
  CASE(SIGN): OPL(r[k] = x[k] < 0 ? -1. : (x[k] > 0 ? 1. : x[k]));
  CASE(COPYSIGN): OPL(r[k] = copysign(x[k], y[k]));
  CASE(IF_ELSE_ZERO): OPL(r[k] = x[k] ? y[k] : 0.);
  CASE(ERF): OPL(r[k] = erf(x[k]));
  CASE(FMIN): OPL(r[k] = fmin(x[k], y[k]));
  CASE(FMAX): OPL(r[k] = fmax(x[k], y[k]));
  CASE(INV): OPL(r[k] = 1. / x[k]);
  CASE(SINH): OPL(r[k] = sinh(x[k]));
  CASE(COSH): OPL(r[k] = cosh(x[k]));
  CASE(TANH): OPL(r[k] = tanh(x[k]));
  CASE(ASINH): OPL(r[k] = asinh(x[k]));
  CASE(ACOSH): OPL(r[k] = acosh(x[k]));
  CASE(ATANH): OPL(r[k] = atanh(x[k]));
  CASE(ATAN2): OPL(r[k] = atan2(x[k], y[k]));
  CASE(LOG1P): OPL(r[k] = log1p(x[k]));
  CASE(EXPM1): OPL(r[k] = expm1(x[k]));
  CASE(HYPOT): OPL(r[k] = hypot(x[k], y[k]));
  CASE(CONST): { double v = consts[a[i]]; OPL(r[k] = v); }
  CASE(INPUT): { const double* s = in + (int64_t)a[i] * m; OPL(r[k] = s[k]); }
  CASE(OUTPUT): { double* d = out + (int64_t)b[i] * m; OPL(d[k] = x[k]); }
#if defined(__GNUC__)
unknown:
  return (int)op[i] + 1;
#else
    default: return (int)op[i] + 1;
    }
  }
  return 0;
#endif
#undef CASE
#undef OPL
}


/* Evaluate a tape at m points (see tape_range). */
int lp_tape_eval(int64_t n_instr, const uint8_t* op, const int32_t* a, const int32_t* b, const int32_t* o,
                 const double* consts, int64_t m, const double* in, double* out, double* w) {
  return tape_range(n_instr, op, a, b, o, consts, m, 0, m, in, out, w);
}

/* out[dst[i]] += vals[src[i]] * coef[i] for i = 0 .. n-1, in that order (a planned sparse product). */
void lp_scatter(int64_t n, const int64_t* dst, const int64_t* src, const double* coef, const double* vals,
                double* out) {
  int64_t i;
  for (i = 0; i < n; i++) out[dst[i]] += vals[src[i]] * coef[i];
}

/* The upper triangle of sum_k A_k^T H_k A_k, accumulated into the dense nx x nx row-major matrix X.
 *
 * H_k [nv x nv] is node k's symmetric Hessian, given by its upper triangle: pattern (h_row[e] <= h_col[e]),
 * values H[e * m + k] (a tape's output: the m nodes of an entry contiguous). A_k [nv x nx] is the node's map,
 * rows k*nv .. k*nv+nv-1 of a CSR matrix (a_ptr, a_col, a_val). Only X[c1][c2] with c1 <= c2 is written. */
void lp_hess_assemble(int64_t m, int64_t nv, int64_t n_h, const int32_t* h_row, const int32_t* h_col,
                      const double* H, const int64_t* a_ptr, const int32_t* a_col, const double* a_val,
                      int64_t nx, double* X) {
  int64_t k, e, p, q;
  for (k = 0; k < m; k++) {
    for (e = 0; e < n_h; e++) {
      double h = H[e * m + k];
      int64_t ra = k * nv + h_row[e], rb = k * nv + h_col[e];
      int diag = h_row[e] == h_col[e];
      if (h == 0.) continue;
      for (p = a_ptr[ra]; p < a_ptr[ra + 1]; p++) {
        int64_t c1 = a_col[p];
        double hv = h * a_val[p];
        for (q = a_ptr[rb]; q < a_ptr[rb + 1]; q++) {
          int64_t c2 = a_col[q];
          double v = hv * a_val[q];
          if (diag) {
            if (c1 <= c2) X[c1 * nx + c2] += v;
          } else if (c1 < c2) {
            X[c1 * nx + c2] += v;
          } else if (c1 > c2) {
            X[c2 * nx + c1] += v;
          } else {
            X[c1 * nx + c1] += 2. * v;
          }
        }
      }
    }
  }
}

/* out[i] = X[idx[i]] and X[idx[i]] = 0 for i = 0 .. n-1: read a pattern out of a dense accumulator and clear it
 * (the entries outside the pattern are never written). */
void lp_gather_clear(int64_t n, const int64_t* idx, double* X, double* out) {
  int64_t i;
  for (i = 0; i < n; i++) {
    out[i] = X[idx[i]];
    X[idx[i]] = 0.;
  }
}
