/* A CVODE peer of the WaterJoint FMU: spec v1's flow-valve joint in C, advanced as a
 * Modelica tool's Co-Simulation FMU advances its model (cvode_peer.c). */
#ifndef CVODE_PEER_H
#define CVODE_PEER_H

/* Spec v1 parameters (shared/spec/model-v1.md); supply p_s, p_t; initial theta_0. */
typedef struct {
    double p_s, p_t, q_rated, dp_rated, f_n, zeta, x_leak, p_tr, d, theta_min, theta_max, v_0, c_l, beta, p_vap, j, m_x,
        m_y, tau_offset, b_v, b_c, b_s, omega_s, omega_reg, k_stop, d_stop, theta_0;
} PeerParams;

typedef struct Peer Peer;

typedef struct {
    unsigned long long steps, failures, rhs, jacobians, setups, solves;
} PeerCounts;

PeerParams peer_maestro(void);
/* Sets a parameter by its FMU name (valve.f_n, load.M_x, p_S, theta_0, ...); 0 if unknown. */
int peer_set(PeerParams *p, const char *name, double value);
Peer *peer_new(const PeerParams *p, double rtol);
/* One communication step [t, t + h] with u and tau_ext held; 0 on failure. */
int peer_step(Peer *peer, double t, double h, double u, double tau_ext);
/* theta, omega, p_A, p_B */
void peer_outputs(const Peer *peer, double out[4]);
PeerCounts peer_counts(const Peer *peer);
void peer_free(Peer *peer);

#endif
