/* An independent reference for the MoorDyn cross-check's purely axial runs
 * (docs/moordyn-crosscheck.md): a vertical line with a load as a 1-D chain of
 * lumped masses, integrated by classical RK4 at a small fixed step. With no lateral
 * seed nothing in either code moves sideways, so the axial chain alone is the whole
 * problem, and this gives its answer without ahcsim's or MoorDyn's solvers.
 *
 * mode 1 (ahcsim's discretization): a mass m'l at each segment's centre, joints
 *   between them of elastic length l, the top and bottom joints of l/2, the load
 *   below the last joint;
 * mode 0 (MoorDyn's): nodes at the segment ends (m'l inside, m'l/2 at the bottom
 *   with the load), springs of length l.
 * Both: spring EA/(elastic length) in tension only, dashpot BA/(elastic length)
 * (c = BA/l given per l-long joint; the half-length end joints of mode 1 have 2c:
 * ahcsim rope.damping.axial_n_s) in tension and compression (MoorDyn's
 * convention, ahcsim rope.damping.in_slack = true), wet
 * weights, tangential rope drag 1/2 rho C_t pi d l |v|v, load drag 1/2 rho C_D S
 * |v|v, load added mass C_A rho V; top heave A g(t) sin(2 pi t/T), g a smoothstep
 * ramp (none if ramp = 0); exact static start; segments of SEG m (default 20),
 * d = 32 mm, rho = 1025, g = 9.81.
 *
 * PRE (optional, default 1): the amplitude is PRE·A until t = 40 s and comes down
 * to A over the next 10 s (a smoothstep): a start on another branch of a
 * response that has more than one (0.5 m / 1.5 s with PRE 1.2 stays on the high
 * one that 0.6 m reaches: docs/moordyn-crosscheck.md).
 *
 * build: cc -O2 -o axial_reference scripts/axial_reference.c -lm
 * usage: axial_reference MODE L m' EA C_t c M V C_A C_DS A T RAMP DURATION DT [SEG [PRE]]
 *   e.g. H5: axial_reference 1 2500 4.0 1.1259e8 0.008 1061.2 6500 3.375 1 7.07 1.2 3.0 10 120 1e-4
 *   (c: the dashpot of an SEG-long joint, BA/SEG)
 * prints every 2 ms: t (s), top tension (N: the line's force on the top point,
 * 0 where it would push, as both codes report it: mode 0 with its top node's
 * weight, inertia and drag), load heave from static (m).
 * Halve DT to check convergence.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int nm; /* masses below the prescribed top */
static double amp, period, ramp, pre = 1, c, *cj, *m, *w, *k, *rest, *drag;

static void top(double t, double *z, double *v) {
  double g = 1, gd = 0, om = 2 * M_PI / period;
  if (ramp > 0 && t < ramp) {
    double u = t / ramp;
    g = 3 * u * u - 2 * u * u * u;
    gd = (6 * u - 6 * u * u) / ramp;
  }
  /* The amplitude's factor f: PRE until 40 s, a smoothstep down to 1 by 50 s. */
  double f = pre, fd = 0;
  if (t >= 50) {
    f = 1;
  } else if (t > 40) {
    double u = (t - 40) / 10;
    f = pre + (1 - pre) * (3 * u * u - 2 * u * u * u);
    fd = (1 - pre) * (6 * u - 6 * u * u) / 10;
  }
  *z = amp * f * g * sin(om * t);
  *v = amp * (f * (gd * sin(om * t) + g * om * cos(om * t)) + fd * g * sin(om * t));
}

/* Tension of spring j (between mass j-1, or the top, and mass j); x is depth. */
static double spring(int j, const double *x, const double *v, double zt, double vt) {
  double xu = j == 0 ? -zt : x[j - 1], vu = j == 0 ? -vt : v[j - 1];
  double s = x[j] - xu - rest[j], rate = v[j] - vu;
  return (s > 0 ? k[j] * s : 0.0) + cj[j] * rate;
}

static void deriv(double t, const double *x, const double *v, double *dx, double *dv) {
  double zt, vt;
  top(t, &zt, &vt);
  double above = spring(0, x, v, zt, vt);
  for (int j = 0; j < nm; j++) {
    double below = j + 1 < nm ? spring(j + 1, x, v, zt, vt) : 0.0;
    dx[j] = v[j];
    dv[j] = (w[j] - above + below - drag[j] * fabs(v[j]) * v[j]) / m[j];
    above = below;
  }
}

int main(int argc, char **argv) {
  if (argc < 16 || argc > 18) {
    fprintf(stderr, "usage: %s MODE L mu EA Ct c M V Ca CdS A T RAMP DURATION DT [SEG [PRE]]\n", argv[0]);
    return 2;
  }
  int mode = atoi(argv[1]);
  double L = atof(argv[2]), mu = atof(argv[3]), ea = atof(argv[4]), ct = atof(argv[5]);
  c = atof(argv[6]);
  double M = atof(argv[7]), V = atof(argv[8]), ca = atof(argv[9]), cds = atof(argv[10]);
  amp = atof(argv[11]);
  period = atof(argv[12]);
  ramp = atof(argv[13]);
  double dur = atof(argv[14]), dt = atof(argv[15]);
  const double rho = 1025, g = 9.81, d = 0.032;
  double seg = argc > 16 ? atof(argv[16]) : 20.0;
  pre = argc > 17 ? atof(argv[17]) : 1.0;
  int n = (int)lround(L / seg);
  double l = L / n, wr = (mu - rho * M_PI * d * d / 4) * g, wl = (M - rho * V) * g;
  double tdrag = 0.5 * rho * ct * M_PI * d, ma = M + ca * rho * V;
  nm = mode == 0 ? n : n + 1;
  m = calloc(nm, sizeof *m), w = calloc(nm, sizeof *w), k = calloc(nm, sizeof *k);
  cj = calloc(nm, sizeof *cj);
  rest = calloc(nm, sizeof *rest), drag = calloc(nm, sizeof *drag);
  for (int j = 0; j < nm; j++) {
    int last = j == nm - 1;
    if (mode == 0) {
      m[j] = last ? mu * l / 2 + ma : mu * l;
      w[j] = last ? wr * l / 2 + wl : wr * l;
      drag[j] = last ? tdrag * l / 2 + 0.5 * rho * cds : tdrag * l;
      rest[j] = l;
    } else {
      m[j] = last ? ma : mu * l;
      w[j] = last ? wl : wr * l;
      drag[j] = last ? 0.5 * rho * cds : tdrag * l;
      rest[j] = (j == 0 || last) ? l / 2 : l;
    }
    k[j] = ea / rest[j];
    cj[j] = c * seg / rest[j];
  }
  double *x = calloc(nm, sizeof *x), *v = calloc(nm, sizeof *v);
  double *xs = calloc(nm, sizeof *xs), *vs = calloc(nm, sizeof *vs);
  double *dx[4], *dv[4];
  for (int s = 0; s < 4; s++) dx[s] = calloc(nm, sizeof **dx), dv[s] = calloc(nm, sizeof **dv);
  /* Static: spring j carries the weight of masses j..nm-1. */
  double below = 0, depth = 0;
  for (int j = nm - 1; j >= 0; j--) below += w[j], xs[j] = below;
  for (int j = 0; j < nm; j++) depth += rest[j] + xs[j] / k[j], x[j] = depth;
  double x0 = x[nm - 1];
  long steps = lround(dur / dt), every = lround(0.002 / dt);
  const double a[3] = {0.5, 0.5, 1.0};
  for (long i = 0; i < steps; i++) {
    double t = i * dt;
    deriv(t, x, v, dx[0], dv[0]);
    for (int s = 0; s < 3; s++) {
      for (int j = 0; j < nm; j++) xs[j] = x[j] + a[s] * dt * dx[s][j], vs[j] = v[j] + a[s] * dt * dv[s][j];
      deriv(t + a[s] * dt, xs, vs, dx[s + 1], dv[s + 1]);
    }
    for (int j = 0; j < nm; j++) {
      x[j] += dt / 6 * (dx[0][j] + 2 * dx[1][j] + 2 * dx[2][j] + dx[3][j]);
      v[j] += dt / 6 * (dv[0][j] + 2 * dv[1][j] + 2 * dv[2][j] + dv[3][j]);
    }
    if ((i + 1) % every == 0) {
      double tn = (i + 1) * dt, zt, vt;
      top(tn, &zt, &vt);
      double tt = spring(0, x, v, zt, vt);
      if (mode == 0) {
        /* MoorDyn's top node (half a segment) moves with the top: the force on
         * the top point carries its wet weight, inertia and drag as well. */
        double z1, v1, z2, v2, e = 1e-6;
        top(tn + e, &z1, &v1);
        top(tn - e, &z2, &v2);
        double at = (v1 - v2) / (2 * e);
        tt += wr * l / 2 + mu * l / 2 * at + tdrag * l / 2 * fabs(vt) * vt;
      }
      tt = fmax(tt, 0);
      printf("%.4f,%.3f,%.6f\n", tn, tt, -(x[nm - 1] - x0));
    }
  }
  return 0;
}
