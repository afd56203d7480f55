/*
 * rod_rk8.c — the default integrator of a rod segment: Prince–Dormand 8(7) with a fixed
 * number of steps, fused with the rod right-hand side (rod.h).
 *
 * Same tableau, same order of operations as GSL's gsl_odeiv2_step_rk8pd (rk8pd.c), so
 * the result is the one gsl_odeiv2_step_apply gives, bit for bit on the same compiler
 * flags (no FMA contraction: -std=c11 turns it off). What is left out: the embedded
 * 7th-order error estimate (fixed steps never read it), the stage combinations of the
 * positions r (the right-hand side never reads r: r is a quadrature of d3, so only its
 * final sum is formed), the calls through a function pointer and the passes over
 * heap vectors of unknown length. The state is held component-major over the columns
 * (value q of column c at [q * NCP + c], the base rod in column 0) so the stage sums and
 * the variational right-hand side run over contiguous, fixed-length arrays.
 */
#include "solver/rod.h"
#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

/* GSL rk8pd.c: b_i,j of stages 2..13 (only the nonzero ones are used below), and the
 * 8th-order weights Abar. */
static const double b21 = 1.0 / 18.0;
static const double b3[] = { 1.0 / 48.0, 1.0 / 16.0 };
static const double b4[] = { 1.0 / 32.0, 0.0, 3.0 / 32.0 };
static const double b5[] = { 5.0 / 16.0, 0.0, -75.0 / 64.0, 75.0 / 64.0 };
static const double b6[] = { 3.0 / 80.0, 0.0, 0.0, 3.0 / 16.0, 3.0 / 20.0 };
static const double b7[] = { 29443841.0 / 614563906.0, 0.0, 0.0, 77736538.0 / 692538347.0,
                             -28693883.0 / 1125000000.0, 23124283.0 / 1800000000.0 };
static const double b8[] = { 16016141.0 / 946692911.0,    0.0,
                             0.0,                         61564180.0 / 158732637.0,
                             22789713.0 / 633445777.0,    545815736.0 / 2771057229.0,
                             -180193667.0 / 1043307555.0 };
static const double b9[] = { 39632708.0 / 573591083.0,    0.0,
                             0.0,                         -433636366.0 / 683701615.0,
                             -421739975.0 / 2616292301.0, 100302831.0 / 723423059.0,
                             790204164.0 / 839813087.0,   800635310.0 / 3783071287.0 };
static const double b10[] = { 246121993.0 / 1340847787.0,     0.0,
                              0.0,                            -37695042795.0 / 15268766246.0,
                              -309121744.0 / 1061227803.0,    -12992083.0 / 490766935.0,
                              6005943493.0 / 2108947869.0,    393006217.0 / 1396673457.0,
                              123872331.0 / 1001029789.0 };
static const double b11[] = { -1028468189.0 / 846180014.0,    0.0,
                              0.0,                            8478235783.0 / 508512852.0,
                              1311729495.0 / 1432422823.0,    -10304129995.0 / 1701304382.0,
                              -48777925059.0 / 3047939560.0,  15336726248.0 / 1032824649.0,
                              -45442868181.0 / 3398467696.0,  3065993473.0 / 597172653.0 };
static const double b12[] = { 185892177.0 / 718116043.0,    0.0,
                              0.0,                          -3185094517.0 / 667107341.0,
                              -477755414.0 / 1098053517.0,  -703635378.0 / 230739211.0,
                              5731566787.0 / 1027545527.0,  5232866602.0 / 850066563.0,
                              -4093664535.0 / 808688257.0,  3962137247.0 / 1805957418.0,
                              65686358.0 / 487910083.0 };
static const double b13[] = { 403863854.0 / 491063109.0,     0.0,
                              0.0,                           -5068492393.0 / 434740067.0,
                              -411421997.0 / 543043805.0,    652783627.0 / 914296604.0,
                              11173962825.0 / 925320556.0,   -13158990841.0 / 6184727034.0,
                              3936647629.0 / 1978049680.0,   -160528059.0 / 685178525.0,
                              248638103.0 / 1413531060.0,    0.0 };
static const double Abar[] = { 14005451.0 / 335480064.0,    0.0,
                               0.0,                         0.0,
                               0.0,                         -59238493.0 / 1068277825.0,
                               181606767.0 / 758867731.0,   561292985.0 / 797845732.0,
                               -1041891430.0 / 1371343529.0, 760417239.0 / 1151165299.0,
                               118820643.0 / 751138087.0,   -528747749.0 / 2220607170.0,
                               1.0 / 4.0 };

/* Segment parameters, component-major like the state (padding columns are zero). */
typedef struct {
  double ell, n[3];
  double de[ROD_MAXCOLS + 1], dn[3][ROD_MAXCOLS + 1];
} seg_soa;

static inline void cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

/* rod_rhs on the component-major state x = (d3, m) of NCP columns: writes
 * the derivatives of (d3, m) to kx and of r to kr, with rod_rhs's exact expressions. */
static inline __attribute__((always_inline)) void rhs(const seg_soa *p, int NCP, const double *x,
                                                      double *kx, double *kr)
{
  const double ell = p->ell;
  const double d3[3] = { x[0], x[NCP], x[2 * NCP] };
  const double m[3] = { x[3 * NCP], x[4 * NCP], x[5 * NCP] };
  double mxd[3], nxd[3];
  cross(m, d3, mxd);
  cross(p->n, d3, nxd);
  for (int q = 0; q < 3; q++) {
    kr[q * NCP] = -ell * d3[q];
    kx[q * NCP] = -ell * mxd[q];
    kx[(3 + q) * NCP] = -ell * nxd[q];
  }
  for (int c = 1; c < NCP; c++) { /* padding columns too: zero in, zero out */
    const double dd3[3] = { x[c], x[NCP + c], x[2 * NCP + c] };
    const double dm[3] = { x[3 * NCP + c], x[4 * NCP + c], x[5 * NCP + c] };
    const double dn[3] = { p->dn[0][c], p->dn[1][c], p->dn[2][c] };
    double a[3], b[3], cc[3], e[3], de = p->de[c];
    cross(dm, d3, a);
    cross(m, dd3, b);
    cross(dn, d3, cc);
    cross(p->n, dd3, e);
    for (int q = 0; q < 3; q++) {
      kr[q * NCP + c] = -ell * dd3[q] - de * d3[q];
      kx[q * NCP + c] = -ell * (a[q] + b[q]) - de * mxd[q];
      kx[(3 + q) * NCP + c] = -ell * (cc[q] + e[q]) - de * nxd[q];
    }
  }
}

/* One stage combination over the (d3, m) part: xt = x + h * (sum), the sum as GSL
 * writes it (left to right, zero coefficients skipped). */
#define STAGE(sum)                                                                             \
  for (int i = 0; i < NX; i++)                                                                 \
    xt[i] = x[i] + h * (sum);
#define K(s) kx[s][i]

static inline __attribute__((always_inline)) void steps_fixed(const seg_soa *p, int NCP, int steps,
                                                              double *x, double *r)
{
  const int NX = 6 * NCP, NR = 3 * NCP;
  double kx[13][6 * (ROD_MAXCOLS + 1)], kr[13][3 * (ROD_MAXCOLS + 1)], xt[6 * (ROD_MAXCOLS + 1)];
  const double h = 1.0 / steps;
  for (int k = 0; k < steps; k++) {
    rhs(p, NCP, x, kx[0], kr[0]);
    for (int i = 0; i < NX; i++)
      xt[i] = x[i] + b21 * h * K(0);
    rhs(p, NCP, xt, kx[1], kr[1]);
    STAGE(b3[0] * K(0) + b3[1] * K(1));
    rhs(p, NCP, xt, kx[2], kr[2]);
    STAGE(b4[0] * K(0) + b4[2] * K(2));
    rhs(p, NCP, xt, kx[3], kr[3]);
    STAGE(b5[0] * K(0) + b5[2] * K(2) + b5[3] * K(3));
    rhs(p, NCP, xt, kx[4], kr[4]);
    STAGE(b6[0] * K(0) + b6[3] * K(3) + b6[4] * K(4));
    rhs(p, NCP, xt, kx[5], kr[5]);
    STAGE(b7[0] * K(0) + b7[3] * K(3) + b7[4] * K(4) + b7[5] * K(5));
    rhs(p, NCP, xt, kx[6], kr[6]);
    STAGE(b8[0] * K(0) + b8[3] * K(3) + b8[4] * K(4) + b8[5] * K(5) + b8[6] * K(6));
    rhs(p, NCP, xt, kx[7], kr[7]);
    STAGE(b9[0] * K(0) + b9[3] * K(3) + b9[4] * K(4) + b9[5] * K(5) + b9[6] * K(6) +
          b9[7] * K(7));
    rhs(p, NCP, xt, kx[8], kr[8]);
    STAGE(b10[0] * K(0) + b10[3] * K(3) + b10[4] * K(4) + b10[5] * K(5) + b10[6] * K(6) +
          b10[7] * K(7) + b10[8] * K(8));
    rhs(p, NCP, xt, kx[9], kr[9]);
    STAGE(b11[0] * K(0) + b11[3] * K(3) + b11[4] * K(4) + b11[5] * K(5) + b11[6] * K(6) +
          b11[7] * K(7) + b11[8] * K(8) + b11[9] * K(9));
    rhs(p, NCP, xt, kx[10], kr[10]);
    STAGE(b12[0] * K(0) + b12[3] * K(3) + b12[4] * K(4) + b12[5] * K(5) + b12[6] * K(6) +
          b12[7] * K(7) + b12[8] * K(8) + b12[9] * K(9) + b12[10] * K(10));
    rhs(p, NCP, xt, kx[11], kr[11]);
    STAGE(b13[0] * K(0) + b13[3] * K(3) + b13[4] * K(4) + b13[5] * K(5) + b13[6] * K(6) +
          b13[7] * K(7) + b13[8] * K(8) + b13[9] * K(9) + b13[10] * K(10) + b13[11] * K(11));
    rhs(p, NCP, xt, kx[12], kr[12]);
#define FINAL(k)                                                                               \
  (Abar[0] * k[0][i] + Abar[5] * k[5][i] + Abar[6] * k[6][i] + Abar[7] * k[7][i] +            \
   Abar[8] * k[8][i] + Abar[9] * k[9][i] + Abar[10] * k[10][i] + Abar[11] * k[11][i] +        \
   Abar[12] * k[12][i])
    for (int i = 0; i < NX; i++)
      x[i] += h * FINAL(kx);
    for (int i = 0; i < NR; i++)
      r[i] += h * FINAL(kr);
#undef FINAL
  }
}
#undef STAGE
#undef K

/* A tangent column that starts at zero with no forcing (d ell = 0, d n = 0) stays
 * exactly zero: on the tip segment the columns of F_N and f | xi are such. Those are
 * skipped, and the live ones packed (col[] maps packed -> column of y). */
static int live_columns(const rod_segment *seg, const double *y, int col[ROD_MAXCOLS + 1])
{
  int nc = 0;
  col[nc++] = 0;
  for (int j = 0; j < seg->ncols; j++) {
    int live = seg->dell[j] != 0;
    for (int q = 0; q < 3; q++)
      live |= seg->dn[j][q] != 0;
    for (int i = 0; i < ROD_NSTATE; i++)
      live |= y[ROD_NSTATE * (j + 1) + i] != 0;
    if (live)
      col[nc++] = j + 1;
  }
  return nc;
}

/* y (column-major, 9 per column: r, d3, m) <-> component-major x = (d3, m), r. */
static void gather(const double *y, const int *col, int nc, int ncp, double *x, double *r)
{
  memset(x, 0, sizeof(double) * 6 * ncp);
  memset(r, 0, sizeof(double) * 3 * ncp);
  for (int c = 0; c < nc; c++)
    for (int q = 0; q < 3; q++) {
      const double *yc = y + ROD_NSTATE * col[c];
      r[q * ncp + c] = yc[q];
      x[q * ncp + c] = yc[3 + q];
      x[(3 + q) * ncp + c] = yc[6 + q];
    }
}

static void scatter(const double *x, const double *r, const int *col, int nc, int ncp, double *y)
{
  for (int c = 0; c < nc; c++)
    for (int q = 0; q < 3; q++) {
      double *yc = y + ROD_NSTATE * col[c];
      yc[q] = r[q * ncp + c];
      yc[3 + q] = x[q * ncp + c];
      yc[6 + q] = x[(3 + q) * ncp + c];
    }
}

/* With 5 tangent columns the stage sums are 36 long: 4-wide AVX halves their cost.
 * Chosen at load time where the CPU has it (an ifunc); lanes round like scalar code and
 * AVX2 without FMA does no contraction, so the bits do not change. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define ROD_RK8_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ROD_RK8_CLONES
#endif

ROD_RK8_CLONES int rod_rk8pd_fixed(const rod_segment *seg, int steps, double y[])
{
  if (steps < 1 || seg->ncols < 0 || seg->ncols > ROD_MAXCOLS)
    return GSL_EINVAL;
  int col[ROD_MAXCOLS + 1];
  int nc = live_columns(seg, y, col);
  /* 1, 3 and 6 columns are the shooting's cases: fixed-length loops for 1, <= 4, 6 */
  int ncp = nc == 1 ? 1 : nc <= 4 ? 4 : ROD_MAXCOLS + 1;
  seg_soa p;
  memset(&p, 0, sizeof p);
  p.ell = seg->ell;
  memcpy(p.n, seg->n, sizeof p.n);
  for (int c = 1; c < nc; c++) {
    p.de[c] = seg->dell[col[c] - 1];
    for (int q = 0; q < 3; q++)
      p.dn[q][c] = seg->dn[col[c] - 1][q];
  }
  double x[6 * (ROD_MAXCOLS + 1)], r[3 * (ROD_MAXCOLS + 1)];
  gather(y, col, nc, ncp, x, r);
  if (ncp == 1)
    steps_fixed(&p, 1, steps, x, r);
  else if (ncp == 4)
    steps_fixed(&p, 4, steps, x, r);
  else
    steps_fixed(&p, ROD_MAXCOLS + 1, steps, x, r);
  scatter(x, r, col, nc, ncp, y);
  return GSL_SUCCESS;
}
