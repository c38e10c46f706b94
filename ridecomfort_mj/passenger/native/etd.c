/* The exponential-Euler (ETD1) stepper of the passenger as a C loop: a port of
 * ridecomfort_mj.passenger.etd.rollout_numpy, operation by operation.
 *
 * Step k from the state x_k in mjData:
 *
 *   ctrl = ctrl_k;  mj_forward;  record sensordata;
 *   key  = bits of the one-sided actuators carrying force;  P = P[key];
 *   dx   = P (qvel, qacc)                 (NumPy's own cblas_dgemv, NumPy's arguments)
 *   mj_integratePos(qpos, dx[0:nv], 1);  qvel += dx[nv:2nv];  time += h;
 *   record qpos, qvel.
 *
 * When the step's engagement pattern has no propagator yet, the loop returns with
 * need_mode set, k at that step and `resume` set; Python computes P for it and calls
 * again, and step k goes on from its mj_forward's results (kept in mjData: the forward
 * is not repeated, so an mjcb_control filter installed by the closed loop sees exactly
 * one call per step). `n_end` (<= n) is where this call stops, so a caller can step in
 * chunks (warnings, progress) and continue. Built with -ffp-contract=off; the
 * matrix-vector product is the very dgemv NumPy's matmul calls, so the runs are
 * bit-identical to the NumPy loop (tests/test_timestep.py).
 */
#include <string.h>
#include <mujoco/mujoco.h>

#define RC_COL_MAJOR 102  /* CblasColMajor */
#define RC_TRANS 112      /* CblasTrans */

typedef void (*rc_gemv64)(int order, int trans, long long m, long long n, double alpha,
                          const double* a, long long lda, const double* x, long long incx,
                          double beta, double* y, long long incy);

typedef struct {
  const mjModel* model;
  mjData* data;
  long long n;               /* steps */
  long long k;               /* next step (in and out) */
  const double* ctrl;        /* n x nu */
  double* qpos_out;          /* n x nq: state after step k */
  double* qvel_out;          /* n x nv */
  double* sens_out;          /* n x nsensordata: sensors at the state before step k */
  double h;                  /* step [s] */
  rc_gemv64 gemv;            /* NumPy's cblas_dgemv */
  int n_one_sided;           /* <= 62 */
  const int* one_sided;      /* actuator ids of the one-sided elements */
  int n_modes;
  const long long* mode_keys;    /* n_modes */
  const double* const* mode_P;   /* n_modes pointers to (2 nv) x (2 nv), row-major */
  long long need_mode;       /* out: the pattern that has no propagator */
  double* f;                 /* 2 nv scratch */
  double* dx;                /* 2 nv scratch */
  long long n_end;           /* stop before this step (<= n) */
  int resume;                /* in and out: step k's mj_forward has been done already */
} rc_etd;

int rc_abi_version(void) { return 2; }
int rc_entry_size(void) { return (int)sizeof(rc_etd); }
/* open_library's ABI check declares these; the stepper keeps no registry */
int rc_register(rc_etd* e) { (void)e; return 0; }
void rc_unregister(rc_etd* e) { (void)e; }

/* Steps from e->k to e->n_end; returns e->n_end when done, else the step that needs a
 * propagator for e->need_mode (with e->resume set). */
long long rc_etd_run(rc_etd* e) {
  const mjModel* m = e->model;
  mjData* d = e->data;
  const int nv = m->nv, nq = m->nq, nu = m->nu, ns = m->nsensordata;
  const long long n2 = 2 * (long long)nv;
  const long long n_end = e->n_end < e->n ? e->n_end : e->n;
  for (; e->k < n_end; e->k++) {
    const long long k = e->k;
    if (!e->resume) {
      memcpy(d->ctrl, e->ctrl + k * nu, sizeof(mjtNum) * nu);
      mj_forward(m, d);
    }
    e->resume = 0;
    long long key = 0;
    for (int i = 0; i < e->n_one_sided; i++) {
      if (d->actuator_force[e->one_sided[i]] != 0.0) key |= 1LL << i;
    }
    const double* P = NULL;
    for (int j = 0; j < e->n_modes; j++) {
      if (e->mode_keys[j] == key) {
        P = e->mode_P[j];
        break;
      }
    }
    if (P == NULL) {
      e->need_mode = key;
      e->resume = 1;
      return k;
    }
    memcpy(e->sens_out + k * ns, d->sensordata, sizeof(mjtNum) * ns);
    memcpy(e->f, d->qvel, sizeof(mjtNum) * nv);
    memcpy(e->f + nv, d->qacc, sizeof(mjtNum) * nv);
    /* y = P f for row-major P: NumPy's call, column-major transposed */
    e->gemv(RC_COL_MAJOR, RC_TRANS, n2, n2, 1.0, P, n2, e->f, 1, 0.0, e->dx, 1);
    mj_integratePos(m, d->qpos, e->dx, 1.0);
    for (int i = 0; i < nv; i++) d->qvel[i] += e->dx[nv + i];
    d->time += e->h;
    memcpy(e->qpos_out + k * nq, d->qpos, sizeof(mjtNum) * nq);
    memcpy(e->qvel_out + k * nv, d->qvel, sizeof(mjtNum) * nv);
  }
  return n_end;
}
