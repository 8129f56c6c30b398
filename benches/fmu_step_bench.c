/* Speed of the packaged FMU through the FMI 2.0 C ABI, as a master sees it.
 *
 * Each FMU (an unzipped WaterJoint.fmu) is dlopened and stepped at 1 ms on the
 * spec's four conformance scenarios (inputs from the CSVs in data/conformance/, the
 * position loop closed here on the FMU's outputs) and on a pressure-valve scenario
 * (valve_type = 1, i = 5 sin 2πt + 2 sin 14πt mA held per step), once with the full pilot
 * stage and once with the reduced one (pvalve.pilot_model = 1; skipped for an FMU without
 * it). A pressure scenario's reference is the first FMU that has it at rtol 1e-10, as the
 * spec gives no vector for it. The work counts
 * come from the FMU itself: fmi2Terminate logs, under logEvents,
 *   integrator statistics: accepted=A rejected=R rhs=F jacobians=J factorizations=L solves=S
 * Built with -DWITH_CVODE it also times a CVODE peer (cvode_peer.c) advanced as a
 * Modelica tool's FMU is: CVodeReInit at every input change, BDF, dense LU with the
 * analytic Jacobian. Repetitions are interleaved across FMUs, scenarios and
 * tolerances; the table gives the median and range of CPU ns per 1 ms step.
 *
 *   fmu_step_bench [--check] [--reps N] [--tol T]... [--only SCENARIO] --vectors DIR LABEL=FMU_DIR...
 *
 * --check: one pass, no timing; exits 1 unless every FMU reports plausible counts
 * and the flow scenarios meet the spec's conformance bounds. scripts/bench-fmu
 * builds and runs it.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef WITH_CVODE
#include "cvode_peer.h"
#endif

/* ---- FMI 2.0 Co-Simulation types, as in fmi2TypesPlatform.h / fmi2FunctionTypes.h ---- */
typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef const char *fmi2String;
typedef int fmi2Status; /* fmi2OK = 0 ... fmi2Pending = 5 */
enum { fmi2OK = 0, fmi2Warning = 1, fmi2CoSimulation = 1 };

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    const char *label;
    char dir[4096];
    void *lib;
    char guid[128];
    fmi2Component (*instantiate)(fmi2String, int, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*set_debug_logging)(fmi2Component, fmi2Boolean, size_t, const fmi2String[]);
    fmi2Status (*setup_experiment)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*enter_init)(fmi2Component);
    fmi2Status (*exit_init)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[]);
    fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    /* variables of modelDescription.xml */
    int n_vars;
    struct { char name[64]; char type; unsigned vr; } vars[1024];
} Fmu;

static void die(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "fmu_step_bench: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    exit(2);
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) die("cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    if (fread(buf, 1, (size_t)n, f) != (size_t)n) die("cannot read %s", path);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* The value of attribute `attr` inside the tag that starts at `tag` (up to its '>'). */
static int attribute(const char *tag, const char *attr, char *out, size_t size) {
    const char *end = strchr(tag, '>');
    char key[64];
    snprintf(key, sizeof key, " %s=\"", attr);
    const char *p = strstr(tag, key);
    if (!p || (end && p > end)) return 0;
    p += strlen(key);
    const char *q = strchr(p, '"');
    if (!q || (size_t)(q - p) >= size) return 0;
    memcpy(out, p, (size_t)(q - p));
    out[q - p] = 0;
    return 1;
}

/* Names, types and value references from modelDescription.xml: never hard-coded, the table may change. */
static void read_model_description(Fmu *fmu) {
    char path[4200];
    snprintf(path, sizeof path, "%s/modelDescription.xml", fmu->dir);
    char *xml = read_file(path);
    const char *root = strstr(xml, "<fmiModelDescription");
    if (!root || !attribute(root, "guid", fmu->guid, sizeof fmu->guid)) die("%s: no guid", path);
    fmu->n_vars = 0;
    for (const char *p = strstr(xml, "<ScalarVariable"); p; p = strstr(p + 1, "<ScalarVariable")) {
        char name[64], vr[32];
        if (!attribute(p, "name", name, sizeof name) || !attribute(p, "valueReference", vr, sizeof vr)) continue;
        const char *child = strchr(p, '>');
        while (child && (child = strchr(child, '<')) && child[1] == '!') child++;
        if (!child || fmu->n_vars == 1024) continue;
        strcpy(fmu->vars[fmu->n_vars].name, name);
        fmu->vars[fmu->n_vars].type = child[1]; /* R(eal), I(nteger), B(oolean), S(tring) */
        fmu->vars[fmu->n_vars].vr = (unsigned)strtoul(vr, NULL, 10);
        fmu->n_vars++;
    }
    free(xml);
}

static int has_var(const Fmu *fmu, const char *name) {
    for (int i = 0; i < fmu->n_vars; i++)
        if (strcmp(fmu->vars[i].name, name) == 0) return 1;
    return 0;
}

static unsigned vr_of(const Fmu *fmu, const char *name, char type) {
    for (int i = 0; i < fmu->n_vars; i++)
        if (strcmp(fmu->vars[i].name, name) == 0) {
            if (fmu->vars[i].type != type) die("%s: %s is not of type %c", fmu->label, name, type);
            return fmu->vars[i].vr;
        }
    die("%s: no variable %s in modelDescription.xml", fmu->label, name);
    return 0;
}

static void *symbol(Fmu *fmu, const char *name) {
    void *s = dlsym(fmu->lib, name);
    if (!s) die("%s: %s missing from the binary", fmu->label, name);
    return s;
}

static void load_fmu(Fmu *fmu, const char *label, const char *dir) {
    fmu->label = label;
    snprintf(fmu->dir, sizeof fmu->dir, "%s", dir);
    char path[4200];
    snprintf(path, sizeof path, "%s/binaries/linux64/WaterJoint.so", dir);
    fmu->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!fmu->lib) die("dlopen %s: %s", path, dlerror());
    fmu->instantiate = symbol(fmu, "fmi2Instantiate");
    fmu->free_instance = symbol(fmu, "fmi2FreeInstance");
    fmu->set_debug_logging = symbol(fmu, "fmi2SetDebugLogging");
    fmu->setup_experiment = symbol(fmu, "fmi2SetupExperiment");
    fmu->enter_init = symbol(fmu, "fmi2EnterInitializationMode");
    fmu->exit_init = symbol(fmu, "fmi2ExitInitializationMode");
    fmu->terminate = symbol(fmu, "fmi2Terminate");
    fmu->set_real = symbol(fmu, "fmi2SetReal");
    fmu->get_real = symbol(fmu, "fmi2GetReal");
    fmu->set_integer = symbol(fmu, "fmi2SetInteger");
    fmu->do_step = symbol(fmu, "fmi2DoStep");
    read_model_description(fmu);
}

/* ---- the logger: parses the statistics line of fmi2Terminate ---- */
typedef struct {
    int found;
    unsigned long long accepted, rejected, rhs, jacobians, factorizations, solves;
} Counts;

static Counts last_counts;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {
    (void)env;
    char text[2048];
    va_list ap;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message, ap);
    va_end(ap);
    const char *line = strstr(text, "integrator statistics:");
    Counts c = {0};
    if (line && sscanf(line, "integrator statistics: accepted=%llu rejected=%llu rhs=%llu jacobians=%llu factorizations=%llu solves=%llu",
                       &c.accepted, &c.rejected, &c.rhs, &c.jacobians, &c.factorizations, &c.solves) == 6) {
        c.found = 1;
        last_counts = c;
    } else if (status > fmi2OK) {
        fprintf(stderr, "[%s %s] %s\n", name ? name : "", category ? category : "", text);
    }
}

/* ---- scenarios ---- */
typedef struct {
    int rows;
    double *time, *u, *tau_ext, *theta, *omega, *p_a, *p_b;
} Vector;

static Vector read_vector(const char *dir, const char *name) {
    char path[4200];
    snprintf(path, sizeof path, "%s/%s.csv", dir, name);
    char *text = read_file(path);
    const char *want[] = {"time", "u", "tau_ext", "theta", "omega", "p_A", "p_B"};
    int col[7], ncols = 0;
    for (int k = 0; k < 7; k++) col[k] = -1;
    char *save = NULL, *line = strtok_r(text, "\r\n", &save);
    for (char *tok = line ? strtok(line, ",") : NULL; tok; tok = strtok(NULL, ","), ncols++)
        for (int k = 0; k < 7; k++)
            if (strcmp(tok, want[k]) == 0) col[k] = ncols;
    for (int k = 0; k < 7; k++)
        if (col[k] < 0) die("%s: no column %s", path, want[k]);
    Vector v = {0};
    double **dst[7] = {&v.time, &v.u, &v.tau_ext, &v.theta, &v.omega, &v.p_a, &v.p_b};
    int cap = 8192;
    for (int k = 0; k < 7; k++) *dst[k] = malloc(sizeof(double) * (size_t)cap);
    while ((line = strtok_r(NULL, "\r\n", &save))) {
        if (v.rows == cap) die("%s: more than %d rows", path, cap);
        double value[64];
        int n = 0;
        for (char *p = line; n < 64; n++) {
            value[n] = strtod(p, &p);
            if (*p != ',') { n++; break; }
            p++;
        }
        if (n != ncols) die("%s: row %d has %d fields, the header %d", path, v.rows + 2, n, ncols);
        for (int k = 0; k < 7; k++) (*dst[k])[v.rows] = value[col[k]];
        v.rows++;
    }
    free(text);
    return v;
}

typedef struct { const char *name; double value; } Setting;

typedef struct {
    const char *name;
    int flow;             /* 1: a conformance vector (flow valve); 0: the pressure-valve scenario */
    int closed_loop;
    double relax;         /* 10x bounds for the vectors that reach the cavitation floor (spec) */
    int pilot_model;      /* pressure scenarios: pvalve.pilot_model (0 = full, 1 = reduced) */
    const Setting *settings;
    Vector vec;
} Scenario;

static const Setting IHA[] = {{"p_S", 141e5}, {"valve.Q_rated", 1.6e-4}, {"valve.f_n", 22.0}, {"actuator.D", 7.5e-5},
                              {"load.J", 31.2}, {"load.M_x", 0.0}, {"friction.b_v", 150.0}, {"friction.b_c", 0.0},
                              {"friction.b_s", 0.0}, {"theta_0", -1.5}, {NULL, 0}};
static const Setting NONE[] = {{NULL, 0}};
static const Setting LOAD_STEPS[] = {{"load.M_x", 0.0}, {"theta_0", 0.5}, {NULL, 0}};

enum { PV_STEPS = 3000 };

/* Controller of maestro_position_loop (spec). */
static double position_loop(double t, double theta, double omega) {
    double ref = t < 0.2 - 1e-9 ? 0.0 : (t < 1.7 - 1e-9 ? 2.0 : 1.0);
    double u = 2.0 * (ref - theta) - 0.05 * omega;
    return u < -1.0 ? -1.0 : (u > 1.0 ? 1.0 : u);
}

static double pv_current(double t) {
    return 5.0 * sin(2.0 * M_PI * t) + 2.0 * sin(14.0 * M_PI * t);
}

typedef struct {
    double ns_per_step;
    int steps;
    Counts counts;
    double dtheta, domega, dp; /* largest deviations from the vector (flow scenarios) */
} Result;

/* The thread's CPU time: on a machine shared with other jobs, time spent descheduled
 * is left out (cache and core sharing still show as spread). */
static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void check_status(const Fmu *fmu, const char *call, fmi2Status s) {
    if (s > fmi2Warning) die("%s: %s returned status %d", fmu->label, call, s);
}

static void track(Result *r, const Vector *v, int row, const double out[4]) {
    r->dtheta = fmax(r->dtheta, fabs(out[0] - v->theta[row]));
    r->domega = fmax(r->domega, fabs(out[1] - v->omega[row]));
    r->dp = fmax(r->dp, fmax(fabs(out[2] - v->p_a[row]), fabs(out[3] - v->p_b[row])));
}

static void record(Vector *v, int row, const double out[4]) {
    v->theta[row] = out[0];
    v->omega[row] = out[1];
    v->p_a[row] = out[2];
    v->p_b[row] = out[3];
}

/* One run; `rec`, if given, receives the outputs at every communication point. */
static Result run_fmu(Fmu *fmu, const Scenario *sc, double tol, Vector *rec) {
    static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};
    char resources[4300];
    snprintf(resources, sizeof resources, "file://%s/resources", fmu->dir);
    /* loggingOn = false keeps logAll (every call) off; only logEvents is switched on. */
    fmi2Component c = fmu->instantiate("bench", fmi2CoSimulation, fmu->guid, resources, &callbacks, 0, 0);
    if (!c) die("%s: fmi2Instantiate failed", fmu->label);
    fmi2String events[] = {"logEvents"};
    check_status(fmu, "fmi2SetDebugLogging", fmu->set_debug_logging(c, 1, 1, events));
    for (const Setting *s = sc->settings; s->name; s++) {
        fmi2ValueReference vr = vr_of(fmu, s->name, 'R');
        check_status(fmu, s->name, fmu->set_real(c, &vr, 1, &s->value));
    }
    if (!sc->flow) {
        fmi2ValueReference vr = vr_of(fmu, "valve_type", 'I');
        fmi2Integer one = 1;
        check_status(fmu, "valve_type", fmu->set_integer(c, &vr, 1, &one));
        if (has_var(fmu, "pvalve.pilot_model")) {
            vr = vr_of(fmu, "pvalve.pilot_model", 'I');
            check_status(fmu, "pvalve.pilot_model", fmu->set_integer(c, &vr, 1, &sc->pilot_model));
        }
    }
    check_status(fmu, "fmi2SetupExperiment", fmu->setup_experiment(c, 1, tol, 0.0, 0, 0.0));
    check_status(fmu, "fmi2EnterInitializationMode", fmu->enter_init(c));
    check_status(fmu, "fmi2ExitInitializationMode", fmu->exit_init(c));

    const fmi2ValueReference out_vr[4] = {vr_of(fmu, "theta", 'R'), vr_of(fmu, "omega", 'R'), vr_of(fmu, "p_A", 'R'), vr_of(fmu, "p_B", 'R')};
    const fmi2ValueReference in_vr[2] = {vr_of(fmu, sc->flow ? "u" : "i", 'R'), vr_of(fmu, "tau_ext", 'R')};
    const Vector *v = &sc->vec;
    Result r = {0};
    r.steps = sc->flow ? v->rows - 1 : PV_STEPS;
    double out[4];
    check_status(fmu, "fmi2GetReal", fmu->get_real(c, out_vr, 4, out));
    if (v->rows) track(&r, v, 0, out);
    if (rec) record(rec, 0, out);
    double t0 = now();
    for (int k = 0; k < r.steps; k++) {
        double t = k * 1e-3, in[2];
        if (sc->flow) {
            in[0] = sc->closed_loop ? position_loop(v->time[k], out[0], out[1]) : v->u[k];
            in[1] = v->tau_ext[k];
        } else {
            in[0] = pv_current(t);
            in[1] = 0.0;
        }
        fmu->set_real(c, in_vr, 2, in);
        fmi2Status s = fmu->do_step(c, t, 1e-3, 1);
        fmu->get_real(c, out_vr, 4, out);
        if (s != fmi2OK) die("%s: %s: fmi2DoStep at t = %g returned %d", fmu->label, sc->name, t, s);
        if (v->rows) track(&r, v, k + 1, out);
        if (rec) record(rec, k + 1, out);
    }
    r.ns_per_step = (now() - t0) / r.steps * 1e9;
    last_counts.found = 0;
    check_status(fmu, "fmi2Terminate", fmu->terminate(c));
    r.counts = last_counts;
    fmu->free_instance(c);
    return r;
}

#ifdef WITH_CVODE
static Result run_peer(const Scenario *sc, double tol) {
    PeerParams p = peer_maestro();
    for (const Setting *s = sc->settings; s->name; s++)
        if (!peer_set(&p, s->name, s->value)) die("cvode peer: unknown setting %s", s->name);
    Peer *peer = peer_new(&p, tol);
    const Vector *v = &sc->vec;
    Result r = {0};
    r.steps = v->rows - 1;
    double out[4];
    peer_outputs(peer, out);
    track(&r, v, 0, out);
    double t0 = now();
    for (int k = 0; k < r.steps; k++) {
        double u = sc->closed_loop ? position_loop(v->time[k], out[0], out[1]) : v->u[k];
        if (!peer_step(peer, k * 1e-3, 1e-3, u, v->tau_ext[k])) die("cvode peer: %s: step at t = %g failed", sc->name, k * 1e-3);
        peer_outputs(peer, out);
        track(&r, v, k + 1, out);
    }
    r.ns_per_step = (now() - t0) / r.steps * 1e9;
    PeerCounts pc = peer_counts(peer);
    r.counts = (Counts){1, pc.steps, pc.failures, pc.rhs, pc.jacobians, pc.setups, pc.solves};
    peer_free(peer);
    return r;
}
#endif

/* Counts a running joint must show: each 1 ms step takes at least one accepted
 * integrator step, and each attempt one Jacobian, one factorisation, 3-8 stage
 * solves and 2-8 evaluations of f (the methods of src/integrator.rs). */
static const char *implausible(const Result *r) {
    const Counts *c = &r->counts;
    unsigned long long attempts = c->accepted + c->rejected;
    if (!c->found) return "no statistics line from fmi2Terminate";
    if (c->accepted < (unsigned long long)r->steps) return "fewer accepted steps than communication steps";
    if (c->rejected > c->accepted) return "more rejected than accepted steps";
    if (c->jacobians != attempts) return "Jacobians != accepted + rejected";
    if (c->factorizations != attempts) return "factorizations != accepted + rejected";
    if (c->solves < 3 * attempts || c->solves > 8 * attempts) return "solves outside 3-8 per step";
    if (c->rhs < 2 * attempts || c->rhs > 8 * attempts) return "RHS evaluations outside 2-8 per step";
    return NULL;
}

/* Spec v1 bounds; 10x for the vectors that reach the cavitation floor. */
static const char *out_of_bounds(const Result *r, const Scenario *sc, double tol) {
    double k = sc->relax;
    if (tol <= 1e-8) {
        if (r->dtheta > 1e-6 * k) return "|dtheta| above the spec bound";
        if (r->domega > 1e-5 * k) return "|domega| above the spec bound";
        if (r->dp > 100.0 * k) return "|dp| above the spec bound";
    } else if (tol <= 1e-6) {
        if (r->dtheta > 1e-4 * k) return "|dtheta| above the spec bound";
        if (r->dp > 1e4 * k) return "|dp| above the spec bound";
    }
    return NULL;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

enum { MAX_FMUS = 6, MAX_TOLS = 4, MAX_REPS = 101, N_SCEN = 6, N_FLOW = 4 };

/* Whether `fmu` can run scenario `sc` (an FMU from before the reduced pilot stage cannot). */
static int runs(const Fmu *fmu, const Scenario *sc) {
    return sc->flow || sc->pilot_model == 0 || has_var(fmu, "pvalve.pilot_model");
}

int main(int argc, char **argv) {
    int check = 0, reps = 5, n_tols = 0, n_fmus = 0;
    double tols[MAX_TOLS];
    const char *vectors = NULL, *only = NULL;
    static Fmu fmus[MAX_FMUS];
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--check") == 0) check = 1;
        else if (strcmp(argv[a], "--reps") == 0 && a + 1 < argc) reps = atoi(argv[++a]);
        else if (strcmp(argv[a], "--tol") == 0 && a + 1 < argc && n_tols < MAX_TOLS) tols[n_tols++] = atof(argv[++a]);
        else if (strcmp(argv[a], "--vectors") == 0 && a + 1 < argc) vectors = argv[++a];
        else if (strcmp(argv[a], "--only") == 0 && a + 1 < argc) only = argv[++a];
        else if (strchr(argv[a], '=') && n_fmus < MAX_FMUS) {
            char *eq = strchr(argv[a], '=');
            *eq = 0;
            load_fmu(&fmus[n_fmus++], argv[a], eq + 1);
        } else die("usage: fmu_step_bench [--check] [--reps N] [--tol T]... --vectors DIR LABEL=FMU_DIR...");
    }
    if (!vectors || n_fmus == 0) die("usage: fmu_step_bench [--check] [--reps N] [--tol T]... --vectors DIR LABEL=FMU_DIR...");
    if (n_tols == 0) { tols[0] = 1e-6; tols[1] = 1e-8; n_tols = 2; }
    if (check) reps = 1;
    if (reps < 1 || reps > MAX_REPS) die("--reps must be 1-%d", MAX_REPS);

    Scenario scen[N_SCEN] = {
        {"iha_valve_step", 1, 0, 10.0, 0, IHA, {0}},
        {"maestro_sine_gravity", 1, 0, 1.0, 0, NONE, {0}},
        {"maestro_load_steps", 1, 0, 10.0, 0, LOAD_STEPS, {0}},
        {"maestro_position_loop", 1, 1, 1.0, 0, NONE, {0}},
        {"pressure_valve_sines", 0, 0, 1.0, 0, NONE, {0}},
        {"pressure_reduced_sines", 0, 0, 1.0, 1, NONE, {0}},
    };
    int selected[N_SCEN], any = 0;
    for (int s = 0; s < N_SCEN; s++) any |= selected[s] = !only || strcmp(only, scen[s].name) == 0;
    if (!any) die("--only: no scenario %s", only);
    for (int s = 0; s < N_FLOW; s++)
        if (selected[s]) scen[s].vec = read_vector(vectors, scen[s].name);
    for (int s = N_FLOW; s < N_SCEN; s++) {
        /* A pressure-valve scenario has no spec vector: its reference is the first FMU that runs it, at rtol 1e-10. */
        int first = 0;
        while (first < n_fmus && !runs(&fmus[first], &scen[s])) first++;
        if (!selected[s] || first == n_fmus) continue;
        Vector ref = {.rows = PV_STEPS + 1};
        double **cols[4] = {&ref.theta, &ref.omega, &ref.p_a, &ref.p_b};
        for (int k = 0; k < 4; k++) *cols[k] = malloc(sizeof(double) * (PV_STEPS + 1));
        run_fmu(&fmus[first], &scen[s], 1e-10, &ref);
        scen[s].vec = ref;
    }

#ifdef WITH_CVODE
    const int peer = !check; /* the peer is timed only */
#else
    const int peer = 0;
#endif
    const int n_impl = n_fmus + peer; /* the peer is the last implementation */
    static double ns[N_SCEN][MAX_TOLS][MAX_FMUS + 1][MAX_REPS];
    static Result last[N_SCEN][MAX_TOLS][MAX_FMUS + 1];
    for (int rep = 0; rep < reps; rep++)
        for (int s = 0; s < N_SCEN; s++)
            for (int t = 0; t < n_tols; t++)
                for (int i = 0; i < n_impl; i++) {
                    if (!selected[s] || (i == n_fmus && !scen[s].flow)) continue; /* the peer has the flow valve only */
                    if (i < n_fmus && !runs(&fmus[i], &scen[s])) continue;
#ifdef WITH_CVODE
                    Result r = i < n_fmus ? run_fmu(&fmus[i], &scen[s], tols[t], NULL) : run_peer(&scen[s], tols[t]);
#else
                    Result r = run_fmu(&fmus[i], &scen[s], tols[t], NULL);
#endif
                    ns[s][t][i][rep] = r.ns_per_step;
                    last[s][t][i] = r;
                }

    int failures = 0;
    printf("%-22s %5s %-8s %21s %7s %6s %6s %6s %6s %6s %6s %9s %9s\n", "scenario", "rtol", "impl", check ? "" : "ns/step med [range]",
           check ? "" : "xCVODE", "acc", "rej", "rhs", "jac", "LU", "solves", "dtheta", "dp [Pa]");
    for (int s = 0; s < N_SCEN; s++)
        for (int t = 0; t < n_tols && selected[s]; t++) {
            double ref = 0.0;
            if (peer && scen[s].flow) ref = median(ns[s][t][n_fmus], reps);
            for (int i = 0; i < n_impl; i++) {
                if (i == n_fmus && !scen[s].flow) continue;
                if (i < n_fmus && !runs(&fmus[i], &scen[s])) continue;
                const Result *r = &last[s][t][i];
                const char *label = i < n_fmus ? fmus[i].label : "cvode";
                char timing[64] = "", ratio[16] = "", acc[16] = "n/a", rej[16] = "", rhs[16] = "", jac[16] = "", lu[16] = "", sol[16] = "";
                if (!check) {
                    double med = median(ns[s][t][i], reps);
                    snprintf(timing, sizeof timing, "%7.0f [%.0f-%.0f]", med, ns[s][t][i][0], ns[s][t][i][reps - 1]);
                    if (ref > 0.0) snprintf(ratio, sizeof ratio, "%.2f", med / ref);
                }
                if (r->counts.found) {
                    double n = r->steps;
                    snprintf(acc, sizeof acc, "%.3f", r->counts.accepted / n);
                    snprintf(rej, sizeof rej, "%.3f", r->counts.rejected / n);
                    snprintf(rhs, sizeof rhs, "%.2f", r->counts.rhs / n);
                    snprintf(jac, sizeof jac, "%.3f", r->counts.jacobians / n);
                    snprintf(lu, sizeof lu, "%.3f", r->counts.factorizations / n);
                    snprintf(sol, sizeof sol, "%.2f", r->counts.solves / n);
                }
                char dth[16], dp[16];
                snprintf(dth, sizeof dth, "%.2e", r->dtheta);
                snprintf(dp, sizeof dp, "%.2e", r->dp);
                printf("%-22s %5.0e %-8s %21s %7s %6s %6s %6s %6s %6s %6s %9s %9s\n", scen[s].name, tols[t], label, timing, ratio, acc, rej, rhs,
                       jac, lu, sol, dth, dp);
                if (check && i < n_fmus) {
                    const char *why = implausible(r);
                    if (!why && scen[s].flow) why = out_of_bounds(r, &scen[s], tols[t]);
                    if (why) {
                        printf("CHECK FAILED: %s, %s, rtol %g: %s\n", label, scen[s].name, tols[t], why);
                        failures++;
                    }
                }
            }
        }
    if (!check)
        printf("CPU ns per 1 ms step incl. fmi2SetReal/fmi2DoStep/fmi2GetReal; median [min-max] of %d interleaved repetitions; "
               "counts per 1 ms step (cvode: steps, failed steps, f evaluations, Jacobians, linear-solver setups, Newton iterations)\n", reps);
    if (check) printf(failures ? "check: %d failure(s)\n" : "check: counts present and plausible, conformance bounds met\n", failures);
    return failures ? 1 : 0;
}
