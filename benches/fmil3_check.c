/* The FMI 3.0 FMUs through FMI Library 3.x (scripts/fmi3-importers): each is parsed, then run
   0.3 s in Co-Simulation (Event Mode, early return) and in Model Exchange (explicit Euler at
   1e-6 s); every warning or error of the library or the FMU is counted, and any fails it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fmilib.h>

static int warnings = 0, errors = 0;

static void wj_jm_log(jm_callbacks* c, jm_string module, jm_log_level_enu_t level, jm_string message) {
    if (level <= jm_log_level_warning) {
        if (level == jm_log_level_warning) warnings++; else errors++;
        printf("FMIL %s [%s]: %s\n", jm_log_level_to_string(level), module, message);
    }
}

static void fmu_log(fmi3_instance_environment_t env, fmi3_status_t status, fmi3_string_t category, fmi3_string_t message) {
    if (status != fmi3_status_ok) {
        if (status == fmi3_status_warning) warnings++; else errors++;
        printf("FMU %s [%s]: %s\n", fmi3_status_to_string(status), category, message);
    }
}

#define OK(call) do { fmi3_status_t s_ = (call); if (s_ != fmi3_status_ok) { printf("%s -> %s\n", #call, fmi3_status_to_string(s_)); errors++; } } while (0)

int main(int argc, char** argv) {
    if (argc != 3) { fprintf(stderr, "usage: check FMU TMPDIR\n"); return 2; }
    jm_callbacks cb = {0};
    cb.malloc = malloc; cb.calloc = calloc; cb.realloc = realloc; cb.free = free;
    cb.logger = wj_jm_log; cb.log_level = jm_log_level_info; cb.context = 0;
    fmi_import_context_t* ctx = fmi_import_allocate_context(&cb);
    if (fmi_import_get_fmi_version(ctx, argv[1], argv[2]) != fmi_version_3_0_enu) { printf("not FMI 3.0\n"); return 1; }
    fmi3_import_t* fmu = fmi3_import_parse_xml(ctx, argv[2], NULL);
    if (!fmu) { printf("parse failed\n"); return 1; }
    printf("%s: %u variables, kind %d\n", fmi3_import_get_model_name(fmu), (unsigned)fmi3_import_get_variable_list_size(fmi3_import_get_variable_list(fmu, 0)), (int)fmi3_import_get_fmu_kind(fmu));
    fmi3_value_reference_t u = fmi3_import_get_variable_vr(fmi3_import_get_variable_by_name(fmu, "u"));
    double half = 0.5;

    if (fmi3_import_create_dllfmu(fmu, fmi3_fmu_kind_cs, NULL, fmu_log) != jm_status_success) { printf("create_dllfmu CS failed\n"); return 1; }
    if (fmi3_import_instantiate_co_simulation(fmu, "cs", NULL, fmi3_false, fmi3_false, fmi3_true, fmi3_true, NULL, 0, NULL) != jm_status_success) { printf("instantiate CS failed\n"); return 1; }
    OK(fmi3_import_enter_initialization_mode(fmu, fmi3_true, 1e-6, 0.0, fmi3_false, 0.0));
    OK(fmi3_import_set_float64(fmu, &u, 1, &half, 1));
    OK(fmi3_import_exit_initialization_mode(fmu));
    fmi3_boolean_t a, b, c, d, e; double next;
    OK(fmi3_import_update_discrete_states(fmu, &a, &b, &c, &d, &e, &next));
    OK(fmi3_import_enter_step_mode(fmu));
    double t = 0.0; int steps = 0;
    while (t < 0.3 - 1e-12) {
        fmi3_boolean_t event, stop, early; double last;
        OK(fmi3_import_do_step(fmu, t, 1e-3, fmi3_true, &event, &stop, &early, &last));
        if (event) { OK(fmi3_import_enter_event_mode(fmu)); OK(fmi3_import_update_discrete_states(fmu, &a, &b, &c, &d, &e, &next)); OK(fmi3_import_enter_step_mode(fmu)); }
        t = last; steps++;
    }
    OK(fmi3_import_terminate(fmu));
    fmi3_import_free_instance(fmu);
    fmi3_import_destroy_dllfmu(fmu);
    printf("CS: %d steps to t = %g\n", steps, t);

    if (fmi3_import_create_dllfmu(fmu, fmi3_fmu_kind_me, NULL, fmu_log) != jm_status_success) { printf("create_dllfmu ME failed\n"); return 1; }
    if (fmi3_import_instantiate_model_exchange(fmu, "me", NULL, fmi3_false, fmi3_false) != jm_status_success) { printf("instantiate ME failed\n"); return 1; }
    OK(fmi3_import_enter_initialization_mode(fmu, fmi3_true, 1e-6, 0.0, fmi3_false, 0.0));
    OK(fmi3_import_set_float64(fmu, &u, 1, &half, 1));
    OK(fmi3_import_exit_initialization_mode(fmu));
    OK(fmi3_import_update_discrete_states(fmu, &a, &b, &c, &d, &e, &next));
    OK(fmi3_import_enter_continuous_time_mode(fmu));
    size_t nx, nz;
    OK(fmi3_import_get_number_of_continuous_states(fmu, &nx));
    OK(fmi3_import_get_number_of_event_indicators(fmu, &nz));
    double x[32], dx[32], z[32];
    OK(fmi3_import_get_continuous_states(fmu, x, nx));
    double h = 1e-6;
    for (int k = 0; k < 300000; k++) {
        OK(fmi3_import_get_derivatives(fmu, dx, nx));
        for (size_t i = 0; i < nx; i++) x[i] += h * dx[i];
        OK(fmi3_import_set_time(fmu, (k + 1) * h));
        OK(fmi3_import_set_continuous_states(fmu, x, nx));
        fmi3_boolean_t enter, stop;
        OK(fmi3_import_completed_integrator_step(fmu, fmi3_true, &enter, &stop));
    }
    OK(fmi3_import_get_event_indicators(fmu, z, nz));
    OK(fmi3_import_terminate(fmu));
    fmi3_import_free_instance(fmu);
    fmi3_import_destroy_dllfmu(fmu);
    printf("ME: %zu states, %zu event indicators, Euler to t = 0.3\n", nx, nz);
    fmi3_import_free(fmu);
    fmi_import_free_context(ctx);
    printf("warnings %d, errors %d\n", warnings, errors);
    return warnings + errors != 0;
}
