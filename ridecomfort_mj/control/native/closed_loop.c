/* The sampled compensator and the actuator dynamics of the closed loop as a native
 * mjcb_control callback.
 *
 * A port of the per-step body of ridecomfort_mj.control.closed_loop.run_closed_loop and
 * ActuatorDynamics.step: at the first control call of step k (the one in the mj_forward
 * at the step's start state x_k, after the position and velocity sensors; RK4 calls the
 * callback three more times per step and those calls leave ctrl as it is)
 *
 *   record x̂_k;  u_cmd = -K x̂_k;  u = gate(actuator(u_cmd));  ctrl[seat] = u;
 *   x̂_{k+1} = M [x̂_k; u (or u_cmd); y_k - y_eq; w_k],   M = [Φ Γu Γy (Γw)].
 *
 * y_k: the three measurement sensors (positions, evaluated before this callback), w_k:
 * entries of ctrl (the seat-track drive, set by the caller before mj_step) or qpos at
 * x_k. The same IEEE operations as the Python loop, in the same order: the two
 * matrix-vector products call the very cblas_dgemv NumPy's matmul calls (a pointer into
 * NumPy's BLAS, with NumPy's arguments for C-contiguous operands: column-major,
 * transposed), because a plain loop sums in another order and the observer (entries of
 * Phi ~1e3 that cancel) amplifies that round-off to ~1e-11 of the forces. Built with
 * -ffp-contract=off; tests/test_closed_loop_native.py checks the runs agree.
 *
 * Entries are keyed by (model, data): each run registers its own, so runs on several
 * mjData at once (mujoco.rollout threads) do not share state.
 */
#include <math.h>
#include <stddef.h>
#include <mujoco/mujoco.h>

#define RC_MAX_ENTRIES 64
#define RC_COL_MAJOR 102  /* CblasColMajor */
#define RC_TRANS 112      /* CblasTrans */

/* cblas_dgemv with 64-bit integers (NumPy's scipy-openblas64) */
typedef void (*rc_gemv64)(int order, int trans, long long m, long long n, double alpha,
                          const double* a, long long lda, const double* x, long long incx,
                          double beta, double* y, long long incy);

typedef struct {
  const mjModel* model;
  const mjData* data;
  int nx;                  /* compensator states */
  int nw;                  /* measured disturbances (0 or more) */
  rc_gemv64 gemv;          /* NumPy's cblas_dgemv */
  const double* M;         /* nx x (nx + 6 + nw), row-major */
  const double* K;         /* 3 x nx, row-major */
  const double* y_eq;      /* 3 */
  int act[3];              /* ctrl index of each seat actuator */
  int meas[3];             /* sensordata address of each measurement */
  const int* w_src;        /* nw: 0 = ctrl, 1 = qpos */
  const int* w_idx;        /* nw: index into ctrl or qpos */
  int use_applied;         /* observer input: 1 applied force, 0 command */
  int calls_per_step;      /* 1 (Euler, implicit) or 4 (RK4) */
  /* actuator dynamics (ActuatorDynamics) */
  int nd;                  /* pure delay [steps] */
  double* dbuf;            /* (nd + 1) x 3 delay buffer */
  int has_pade; double pade_c; double pade_u[3]; double pade_f[3];
  int has_lag; double lag_a; double lag_y[3];
  int has_lim; double lim[3];
  int push;
  /* state and records */
  double* xh;              /* nx: the estimate x̂_k (updated in place) */
  double* z;               /* nx + 6 + nw scratch */
  long long calls;         /* callback calls on this (model, data) */
  long long steps;         /* steps begun */
  long long n;             /* rows of the records */
  double* rec_xh;          /* n x nx */
  double* rec_cmd;         /* n x 3 */
  double* rec_app;         /* n x 3 */
  int gate[3];             /* sensordata address of each actuator's pad force, -1: none */
} rc_filter;

static rc_filter* entries[RC_MAX_ENTRIES];

int rc_abi_version(void) { return 3; }
int rc_entry_size(void) { return (int)sizeof(rc_filter); }

int rc_register(rc_filter* e) {
  for (int i = 0; i < RC_MAX_ENTRIES; i++) {
    if (!entries[i]) { entries[i] = e; return i; }
  }
  return -1;
}

void rc_unregister(rc_filter* e) {
  for (int i = 0; i < RC_MAX_ENTRIES; i++) {
    if (entries[i] == e) entries[i] = NULL;
  }
}

static void actuator_step(rc_filter* e, double* u) {
  if (e->nd) {
    long long k = e->steps;  /* this step's index */
    double* slot = e->dbuf + 3 * (k % (e->nd + 1));
    for (int i = 0; i < 3; i++) slot[i] = u[i];
    if (k >= e->nd) {
      const double* out = e->dbuf + 3 * ((k + 1) % (e->nd + 1));
      for (int i = 0; i < 3; i++) u[i] = out[i];
    } else {
      for (int i = 0; i < 3; i++) u[i] = 0.0;
    }
  }
  if (e->has_pade) {
    for (int i = 0; i < 3; i++) {
      double f = e->pade_c * u[i] + e->pade_u[i] - e->pade_c * e->pade_f[i];
      e->pade_u[i] = u[i];
      e->pade_f[i] = f;
      u[i] = f;
    }
  }
  if (e->has_lag) {
    for (int i = 0; i < 3; i++) {
      e->lag_y[i] = e->lag_a * e->lag_y[i] + (1.0 - e->lag_a) * u[i];
      u[i] = e->lag_y[i];
    }
  }
  if (e->has_lim) {  /* np.clip(u, -lim, lim) */
    for (int i = 0; i < 3; i++) {
      double v = u[i] < -e->lim[i] ? -e->lim[i] : u[i];
      u[i] = v > e->lim[i] ? e->lim[i] : v;
    }
  }
  if (e->push) {
    for (int i = 0; i < 3; i++) u[i] = u[i] < 0.0 ? 0.0 : u[i];
  }
}

static void filter_step(rc_filter* e, mjData* d) {
  const int nx = e->nx, nz = e->nx + 6 + e->nw;
  const long long k = e->steps;
  double ucmd[3], u[3];
  if (k < e->n) {
    double* r = e->rec_xh + (size_t)k * nx;
    for (int j = 0; j < nx; j++) r[j] = e->xh[j];
  }
  double s[3];
  e->gemv(RC_COL_MAJOR, RC_TRANS, nx, 3, 1.0, e->K, nx, e->xh, 1, 0.0, s, 1);  /* K @ x̂ */
  for (int i = 0; i < 3; i++) {
    ucmd[i] = -s[i];
    u[i] = ucmd[i];
  }
  actuator_step(e, u);
  /* contact_gate: a push-only pad passes no force while open and pulls at most by its own
   * force; the pad-force sensors still hold x_(k-1) (acc stage, evaluated after this call) */
  for (int i = 0; i < 3; i++) {
    if (e->gate[i] >= 0) {
      double f = d->sensordata[e->gate[i]];
      u[i] = f <= 0.0 ? 0.0 : (u[i] < -f ? -f : u[i]);
    }
  }
  for (int i = 0; i < 3; i++) d->ctrl[e->act[i]] = u[i];
  if (k < e->n) {
    for (int i = 0; i < 3; i++) {
      e->rec_cmd[3 * k + i] = ucmd[i];
      e->rec_app[3 * k + i] = u[i];
    }
  }
  double* z = e->z;
  for (int j = 0; j < nx; j++) z[j] = e->xh[j];
  for (int i = 0; i < 3; i++) z[nx + i] = e->use_applied ? u[i] : ucmd[i];
  for (int i = 0; i < 3; i++) z[nx + 3 + i] = d->sensordata[e->meas[i]] - e->y_eq[i];
  for (int i = 0; i < e->nw; i++)
    z[nx + 6 + i] = e->w_src[i] ? d->qpos[e->w_idx[i]] : d->ctrl[e->w_idx[i]];
  /* x̂ = M @ z; z holds the old estimate, so writing x̂ does not alias an input */
  e->gemv(RC_COL_MAJOR, RC_TRANS, nz, nx, 1.0, e->M, nz, z, 1, 0.0, e->xh, 1);
  e->steps = k + 1;
}

void rc_control(const mjModel* m, mjData* d) {
  for (int i = 0; i < RC_MAX_ENTRIES; i++) {
    rc_filter* e = entries[i];
    if (e && e->model == m && e->data == d) {
      long long c = e->calls++;
      if (c % e->calls_per_step == 0) filter_step(e, d);
      return;
    }
  }
}
