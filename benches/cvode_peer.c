/* The CVODE peer: spec v1's joint with the four-way flow servovalve (baseline
 * configuration, docs/spec.md), written out in C with its analytic
 * Jacobian, and advanced the way a Modelica tool's Co-Simulation FMU with CVODE
 * advances its model: the inputs change at every 1 ms communication point, so each
 * fmi2DoStep re-initialises CVODE there (CVodeReInit) and integrates to exactly
 * t + h (stop time): BDF, Newton with a dense LU, same tolerances as WaterJoint's.
 * The cavitation floor is the spec's (p' = 0 at p <= p_vap when falling); the
 * pressures are put back on the floor at each re-initialisation. SUNDIALS 6. */
#include "cvode_peer.h"

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

enum { X_V, V_V, P_A, P_B, THETA, OMEGA, N };

struct Peer {
    PeerParams p;
    double u, tau_ext;
    SUNContext ctx;
    void *cvode;
    N_Vector y, atol;
    SUNMatrix a;
    SUNLinearSolver ls;
    PeerCounts counts;
};

PeerParams peer_maestro(void) {
    return (PeerParams){.p_s = 211e5, .p_t = 1e5, .q_rated = 9.1667e-5, .dp_rated = 70e5, .f_n = 80.0, .zeta = 0.7,
                        .x_leak = 0.025, .p_tr = 1e5, .d = 6.2e-5, .theta_min = -2.35619449, .theta_max = 2.35619449,
                        .v_0 = 3.0e-5, .c_l = 5.0e-13, .beta = 1.5e9, .p_vap = 2.3e3, .j = 10.0, .m_x = 260.0, .m_y = 0.0,
                        .tau_offset = 0.0, .b_v = 60.1, .b_c = 17.3, .b_s = 17.3, .omega_s = 0.05, .omega_reg = 2e-3,
                        .k_stop = 1e6, .d_stop = 1e4, .theta_0 = 0.0};
}

int peer_set(PeerParams *p, const char *name, double value) {
    static const struct { const char *name; size_t offset; } names[] = {
        {"p_S", offsetof(PeerParams, p_s)}, {"p_T", offsetof(PeerParams, p_t)},
        {"valve.Q_rated", offsetof(PeerParams, q_rated)}, {"valve.f_n", offsetof(PeerParams, f_n)},
        {"actuator.D", offsetof(PeerParams, d)}, {"load.J", offsetof(PeerParams, j)},
        {"load.M_x", offsetof(PeerParams, m_x)}, {"friction.b_v", offsetof(PeerParams, b_v)},
        {"friction.b_c", offsetof(PeerParams, b_c)}, {"friction.b_s", offsetof(PeerParams, b_s)},
        {"theta_0", offsetof(PeerParams, theta_0)},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(names[i].name, name) == 0) {
            *(double *)((char *)p + names[i].offset) = value;
            return 1;
        }
    return 0;
}

/* Orifice law g(dp) and g'(dp): turbulent above p_tr, the C1 Lagrange blend below. */
static void orifice(double dp, double p_tr, double *g, double *dg) {
    double a = fabs(dp);
    if (a >= p_tr) {
        double r = sqrt(a);
        *g = dp < 0.0 ? -r : r;
        *dg = 0.5 / r;
    } else {
        double k = 1.0 / (2.0 * p_tr * sqrt(p_tr));
        *g = dp * (3.0 * p_tr - a) * k;
        *dg = (3.0 * p_tr - 2.0 * a) * k;
    }
}

/* f and, if jac != NULL, df/dy (row-major jac[i*N + j] = d f_i / d y_j). */
static void model(const Peer *peer, const double *y, double *f, double *jac) {
    const PeerParams *p = &peer->p;
    double wn = 2.0 * M_PI * p->f_n;
    double u_c = fmin(1.0, fmax(-1.0, peer->u));
    double x = fmin(1.0, fmax(-1.0, y[X_V])), dx = fabs(y[X_V]) < 1.0 ? 1.0 : 0.0;
    double k_v = p->q_rated / sqrt(p->dp_rated / 2.0);
    double pos = x > 0.0 ? x : 0.0, dpos = x > 0.0 ? 1.0 : 0.0;
    double neg = x < 0.0 ? -x : 0.0, dneg = x < 0.0 ? -1.0 : 0.0;
    double a_pa = pos + p->x_leak, a_bt = pos + p->x_leak, a_at = neg + p->x_leak, a_pb = neg + p->x_leak;
    double p_a = y[P_A], p_b = y[P_B], theta = y[THETA], omega = y[OMEGA];
    double g_pa, dg_pa, g_at, dg_at, g_pb, dg_pb, g_bt, dg_bt;
    orifice(p->p_s - p_a, p->p_tr, &g_pa, &dg_pa);
    orifice(p_a - p->p_t, p->p_tr, &g_at, &dg_at);
    orifice(p->p_s - p_b, p->p_tr, &g_pb, &dg_pb);
    orifice(p_b - p->p_t, p->p_tr, &g_bt, &dg_bt);
    double v_a = p->v_0 + p->d * (theta - p->theta_min), v_b = p->v_0 + p->d * (p->theta_max - theta);
    double q_l = p->c_l * (p_a - p_b);
    double net_a = k_v * (a_pa * g_pa - a_at * g_at) - p->d * omega - q_l;
    double net_b = k_v * (a_pb * g_pb - a_bt * g_bt) + p->d * omega + q_l;
    double dp_a = p->beta / v_a * net_a, dp_b = p->beta / v_b * net_b;
    int floor_a = p_a <= p->p_vap && dp_a < 0.0, floor_b = p_b <= p->p_vap && dp_b < 0.0;

    double s = tanh(omega / p->omega_reg), e = exp(-fabs(omega) / p->omega_s);
    double coulomb = p->b_c + (p->b_s - p->b_c) * e;
    double tau_f = p->b_v * omega + s * coulomb;
    double sn = sin(theta), cs = cos(theta);
    double tau_g = p->m_x * sn + p->m_y * cs;
    double tau_stop = 0.0, dstop_theta = 0.0, dstop_omega = 0.0;
    if (theta > p->theta_max || theta < p->theta_min) {
        double limit = theta > p->theta_max ? p->theta_max : p->theta_min;
        tau_stop = -p->k_stop * (theta - limit) - p->d_stop * omega;
        dstop_theta = -p->k_stop;
        dstop_omega = -p->d_stop;
    }
    double torque = p->d * (p_a - p_b) - tau_f - tau_g - p->tau_offset + peer->tau_ext + tau_stop;

    f[X_V] = y[V_V];
    f[V_V] = wn * wn * (u_c - y[X_V]) - 2.0 * p->zeta * wn * y[V_V];
    f[P_A] = floor_a ? 0.0 : dp_a;
    f[P_B] = floor_b ? 0.0 : dp_b;
    f[THETA] = omega;
    f[OMEGA] = torque / p->j;
    if (!jac) return;

    memset(jac, 0, sizeof(double) * N * N);
    jac[X_V * N + V_V] = 1.0;
    jac[V_V * N + X_V] = -wn * wn;
    jac[V_V * N + V_V] = -2.0 * p->zeta * wn;
    if (!floor_a) {
        double ka = p->beta / v_a;
        jac[P_A * N + X_V] = ka * k_v * (dpos * g_pa - dneg * g_at) * dx;
        jac[P_A * N + P_A] = ka * (-k_v * a_pa * dg_pa - k_v * a_at * dg_at - p->c_l);
        jac[P_A * N + P_B] = ka * p->c_l;
        jac[P_A * N + THETA] = -p->beta * p->d / (v_a * v_a) * net_a;
        jac[P_A * N + OMEGA] = -ka * p->d;
    }
    if (!floor_b) {
        double kb = p->beta / v_b;
        jac[P_B * N + X_V] = kb * k_v * (dneg * g_pb - dpos * g_bt) * dx;
        jac[P_B * N + P_A] = kb * p->c_l;
        jac[P_B * N + P_B] = kb * (-k_v * a_pb * dg_pb - k_v * a_bt * dg_bt - p->c_l);
        jac[P_B * N + THETA] = p->beta * p->d / (v_b * v_b) * net_b;
        jac[P_B * N + OMEGA] = kb * p->d;
    }
    double ds = (1.0 - s * s) / p->omega_reg;
    double de = -(omega < 0.0 ? -1.0 : 1.0) / p->omega_s * e;
    jac[THETA * N + OMEGA] = 1.0;
    jac[OMEGA * N + P_A] = p->d / p->j;
    jac[OMEGA * N + P_B] = -p->d / p->j;
    jac[OMEGA * N + THETA] = (-(p->m_x * cs - p->m_y * sn) + dstop_theta) / p->j;
    jac[OMEGA * N + OMEGA] = (-(p->b_v + ds * coulomb + s * (p->b_s - p->b_c) * de) + dstop_omega) / p->j;
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data) {
    (void)t;
    model(data, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), NULL);
    return 0;
}

static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jm, void *data, N_Vector t1, N_Vector t2, N_Vector t3) {
    (void)t, (void)fy, (void)t1, (void)t2, (void)t3;
    double f[N], jac[N * N];
    model(data, N_VGetArrayPointer(y), f, jac);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) SM_ELEMENT_D(jm, i, j) = jac[i * N + j];
    return 0;
}

Peer *peer_new(const PeerParams *p, double rtol) {
    Peer *peer = calloc(1, sizeof *peer);
    peer->p = *p;
    if (SUNContext_Create(NULL, &peer->ctx)) abort();
    peer->y = N_VNew_Serial(N, peer->ctx);
    peer->atol = N_VNew_Serial(N, peer->ctx);
    double *y = N_VGetArrayPointer(peer->y), *atol = N_VGetArrayPointer(peer->atol);
    double balance = 0.5 * (p->p_s + p->p_t);
    double init[N] = {0.0, 0.0, balance, balance, p->theta_0, 0.0};
    /* WaterJoint's absolute tolerances (src/joint.rs): rtol times a nominal magnitude. */
    double nominal[N] = {1.0, 2.0 * M_PI * p->f_n, 1e5, 1e5, 1.0, 1.0};
    for (int i = 0; i < N; i++) {
        y[i] = init[i];
        atol[i] = rtol * nominal[i];
    }
    peer->cvode = CVodeCreate(CV_BDF, peer->ctx);
    peer->a = SUNDenseMatrix(N, N, peer->ctx);
    peer->ls = SUNLinSol_Dense(peer->y, peer->a, peer->ctx);
    if (!peer->cvode || CVodeInit(peer->cvode, rhs, 0.0, peer->y) || CVodeSVtolerances(peer->cvode, rtol, peer->atol) ||
        CVodeSetUserData(peer->cvode, peer) || CVodeSetLinearSolver(peer->cvode, peer->ls, peer->a) ||
        CVodeSetJacFn(peer->cvode, jacobian) || CVodeSetMaxNumSteps(peer->cvode, 100000))
        abort();
    return peer;
}

int peer_step(Peer *peer, double t, double h, double u, double tau_ext) {
    peer->u = u;
    peer->tau_ext = tau_ext;
    double *y = N_VGetArrayPointer(peer->y);
    y[P_A] = fmax(y[P_A], peer->p.p_vap);
    y[P_B] = fmax(y[P_B], peer->p.p_vap);
    sunrealtype reached;
    if (CVodeReInit(peer->cvode, t, peer->y) || CVodeSetStopTime(peer->cvode, t + h)) return 0;
    int flag = CVode(peer->cvode, t + h, peer->y, &reached, CV_NORMAL);
    /* CVodeReInit zeroes CVODE's counters: add them up per step. */
    long steps, etf, ncf, nfe, nfe_ls, nje, nsetups, nni;
    CVodeGetNumSteps(peer->cvode, &steps);
    CVodeGetNumErrTestFails(peer->cvode, &etf);
    CVodeGetNumNonlinSolvConvFails(peer->cvode, &ncf);
    CVodeGetNumRhsEvals(peer->cvode, &nfe);
    CVodeGetNumLinRhsEvals(peer->cvode, &nfe_ls);
    CVodeGetNumJacEvals(peer->cvode, &nje);
    CVodeGetNumLinSolvSetups(peer->cvode, &nsetups);
    CVodeGetNumNonlinSolvIters(peer->cvode, &nni);
    peer->counts.steps += (unsigned long long)steps;
    peer->counts.failures += (unsigned long long)(etf + ncf);
    peer->counts.rhs += (unsigned long long)(nfe + nfe_ls);
    peer->counts.jacobians += (unsigned long long)nje;
    peer->counts.setups += (unsigned long long)nsetups;
    peer->counts.solves += (unsigned long long)nni;
    return flag >= 0;
}

void peer_outputs(const Peer *peer, double out[4]) {
    const double *y = N_VGetArrayPointer(peer->y);
    out[0] = y[THETA];
    out[1] = y[OMEGA];
    out[2] = y[P_A];
    out[3] = y[P_B];
}

PeerCounts peer_counts(const Peer *peer) {
    return peer->counts;
}

void peer_free(Peer *peer) {
    CVodeFree(&peer->cvode);
    SUNLinSolFree(peer->ls);
    SUNMatDestroy(peer->a);
    N_VDestroy(peer->y);
    N_VDestroy(peer->atol);
    SUNContext_Free(&peer->ctx);
    free(peer);
}
