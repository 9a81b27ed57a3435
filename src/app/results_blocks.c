/* results_blocks.c - the results schema beyond a run's results (results.h):
 * the blocks "derived" (every results.json), decay's "results", fit --json,
 * identify's and predict's blocks, each a table of its fields in the order
 * written; the writer that writes a block by its table; their print for the
 * docs (after results.c's three tables).
 *
 * Method. A row names its field, or refers to a run's field (nf_result_fields)
 * or a sweep's column (nf_sweep_column_of) whose name, unit and meaning it
 * takes, so a name is spelled once. The writer checks that the rows come in
 * table order and with their type, so what a command writes is its table. */
#include "netfrac/results.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>

#include "netfrac/io.h"

static const nf_block_field nf_derived_fields[NF_DERIVED_COUNT] = {
    [NF_DERIVED_LAW] = {"law", NF_RESULT_STRING, "-", "the strand law",
                        "nf_strand_info.law", -1, -1, 0},
    [NF_DERIVED_REFERENCE] = {"reference", NF_RESULT_STRING, "-", "the reference state",
                              "nf_strand_info.reference", -1, -1, 0},
    [NF_DERIVED_F_F] = {"f_f", NF_RESULT_NUMBER, "force", "rupture force",
                        "nf_strand_info.f_f", -1, -1, 0},
    [NF_DERIVED_L_F] = {"L_f", NF_RESULT_NUMBER, "length", "strand length at rupture",
                        "nf_strand_info.L_f", -1, -1, 0},
    [NF_DERIVED_L0] = {"L0", NF_RESULT_NUMBER, "length",
                       "strand length at rest, the spacing", "nf_strand_info.L0", -1, -1,
                       0},
    [NF_DERIVED_K1] = {"K1", NF_RESULT_NUMBER, "force",
                       "m-FJC entropic force (null: other laws)", "nf_strand_info.K1", -1,
                       -1, 0},
    [NF_DERIVED_K2] = {"K2", NF_RESULT_NUMBER, "force",
                       "m-FJC stretching force (null: other laws)", "nf_strand_info.K2",
                       -1, -1, 0},
    [NF_DERIVED_LX] = {"Lx", NF_RESULT_NUMBER, "length",
                       "m-FJC crossover length (null: other laws)", "nf_strand_info.Lx",
                       -1, -1, 0},
    [NF_DERIVED_K_LIN] = {"k_lin", NF_RESULT_NUMBER, "force/length",
                          "linear stiffness (null: other laws)", "nf_strand_info.k_lin",
                          -1, -1, 0},
    [NF_DERIVED_K0] = {"k0", NF_RESULT_NUMBER, "force/length", "stiffness at zero force",
                       "nf_strand_info.k0", -1, -1, 0},
    [NF_DERIVED_F_L0] = {"f_L0", NF_RESULT_NUMBER, "force", "force at L0 (0 stress-free)",
                         "nf_strand_info.f_L0", -1, -1, 0},
    [NF_DERIVED_U_STRAND] = {"U_strand", NF_RESULT_NUMBER, "force*length",
                             "energy of one strand from L0 to L_f, int f dL",
                             "nf_strand_info.U_strand", -1, -1, 0},
    [NF_DERIVED_TABLE_POINTS] = {"table_points", NF_RESULT_INTEGER, "-",
                                 "rows of the strand table (0: other laws)",
                                 "nf_strand_info.table_points", -1, -1, 0},
};
const nf_field_block nf_derived_block = {
    "derived",
    "`derived` of every `results.json` (`run`, `decay`, `identify`, `predict`): the "
    "strand law as created",
    nf_derived_fields, NF_DERIVED_COUNT};

static const nf_block_field nf_decay_fields[NF_DECAY_RESULT_COUNT] = {
    [NF_DECAY_RESULT_U_STRAND] =
        {"U_strand", NF_RESULT_NUMBER, "force*length",
         "local energy: the bridging strand's own, int f dL from L0 to L_f",
         "nf_decay_result.U_strand", -1, -1, 0},
    [NF_DECAY_RESULT_U_NONLOCAL] =
        {"U_nonlocal", NF_RESULT_NUMBER, "force*length",
         "nonlocal energy: the work of the force decay after rupture",
         "nf_decay_result.U_nonlocal", -1, -1, 0},
    [NF_DECAY_RESULT_U_TOTAL] = {"U_total", NF_RESULT_NUMBER, "force*length",
                                 "U_strand + U_nonlocal",
                                 "nf_decay_result.U_strand + U_nonlocal", -1, -1, 0},
    [NF_DECAY_RESULT_N_SPRINGS] =
        {"n_springs", NF_RESULT_INTEGER, "-",
         "springs replacing the bridging strand (3D: its equivalents too)",
         "nf_decay_result.n_springs", -1, -1, 0},
    [NF_DECAY_RESULT_EQUIVALENT_TOL_OVER_LF] =
        {"equivalent_tol_over_Lf", NF_RESULT_NUMBER, "-",
         "how close to the bridging strand's length an equivalent strand is, / L_f",
         "NF_DECAY_EQUIVALENT_TOL", -1, -1, 0},
    [NF_DECAY_RESULT_DISTANCE_SPREAD_OVER_LF] =
        {"distance_spread_over_Lf", NF_RESULT_NUMBER, "-",
         "largest spread of the springs' end distances / L_f",
         "nf_decay_result.D_spread / L_f", -1, -1, 0},
    [NF_DECAY_RESULT_GAMMA0_OVER_M] =
        {NULL, NF_RESULT_NUMBER, NULL, NULL,
         "nf_puretest_result.gamma0_over_M (the pure-shear test of the case)",
         NF_RESULT_GAMMA0_OVER_M, -1, 0},
    [NF_DECAY_RESULT_RELATIVE_DIFFERENCE] = {"relative_difference", NF_RESULT_NUMBER, "-",
                                             "(U_total - gamma0/M) / (gamma0/M)",
                                             "U_total, nf_puretest_result.gamma0_over_M",
                                             -1, -1, 0},
    [NF_DECAY_RESULT_U_STRAND_OVER_FL] = {"U_strand_over_fL", NF_RESULT_NUMBER, "-",
                                          "U_strand / (f_f L_f)",
                                          "nf_decay_result.U_strand", -1, -1, 0},
    [NF_DECAY_RESULT_U_NONLOCAL_OVER_FL] = {"U_nonlocal_over_fL", NF_RESULT_NUMBER, "-",
                                            "U_nonlocal / (f_f L_f)",
                                            "nf_decay_result.U_nonlocal", -1, -1, 0},
    [NF_DECAY_RESULT_U_TOTAL_OVER_FL] = {"U_total_over_fL", NF_RESULT_NUMBER, "-",
                                         "U_total / (f_f L_f)", "U_total", -1, -1, 0},
    [NF_DECAY_RESULT_ALPHA] =
        {NULL, NF_RESULT_NUMBER, NULL, NULL,
         "nf_puretest_result.alpha (the pure-shear test of the case)", NF_RESULT_ALPHA,
         -1, 0},
    [NF_DECAY_RESULT_END_DISTANCE_OVER_LF] =
        {"end_distance_over_Lf", NF_RESULT_NUMBER, "-",
         "distance of the broken ends at the end / L_f",
         "nf_decay_result.end_distance / L_f", -1, -1, 0},
    [NF_DECAY_RESULT_RELAXATION_LENGTH_OVER_LF] =
        {"relaxation_length_over_Lf", NF_RESULT_NUMBER, "-",
         "end distance beyond L_f / L_f", "nf_decay_result.relaxation_length / L_f", -1,
         -1, 0},
    [NF_DECAY_RESULT_N_LOOP] = {"n_loop", NF_RESULT_INTEGER, "-",
                                "strands of the smallest closed loop",
                                "nf_lattice_n_loop(network.lattice)", -1, -1, 0},
    [NF_DECAY_RESULT_N_LOOP_MINUS_2] = {"n_loop_minus_2", NF_RESULT_INTEGER, "-",
                                        "n_loop - 2",
                                        "nf_lattice_n_loop(network.lattice) - 2", -1, -1,
                                        0},
    [NF_DECAY_RESULT_END] = {"end", NF_RESULT_STRING, "-",
                             "how the decay ended: force tolerance, distance, ...",
                             "nf_decay_end_name(nf_decay_result.end)", -1, -1, 0},
    [NF_DECAY_RESULT_END_CODE] = {"end_code", NF_RESULT_INTEGER, "-",
                                  "the same as a number", "nf_decay_result.end", -1, -1,
                                  0},
    [NF_DECAY_RESULT_MESSAGE] = {"message", NF_RESULT_STRING, "-", "the end in words",
                                 "nf_decay_result.message", -1, -1, 0},
    [NF_DECAY_RESULT_SPRING_STIFFNESS] = {"spring_stiffness", NF_RESULT_NUMBER,
                                          "force/length",
                                          "stiffness of the pulling spring",
                                          "nf_decay_result.k_spring", -1, -1, 0},
    [NF_DECAY_RESULT_SPRING_STIFFNESS_OVER_STRAND] =
        {"spring_stiffness_over_strand", NF_RESULT_NUMBER, "-",
         "the spring's stiffness / the strand's dF/dL at h_c", "decay.stiffness", -1, -1,
         0},
    [NF_DECAY_RESULT_STRAND_STIFFNESS] = {"strand_stiffness", NF_RESULT_NUMBER,
                                          "force/length",
                                          "the bridging strand's dF/dL at h_c",
                                          "nf_decay_result.k_strand", -1, -1, 0},
    [NF_DECAY_RESULT_ENERGY_BALANCE_ERROR] = {"energy_balance_error", NF_RESULT_NUMBER,
                                              "-", "relative error of the energy balance",
                                              "nf_decay_result.balance_error", -1, -1, 0},
    [NF_DECAY_RESULT_ENERGY_BALANCE_TOL] = {"energy_balance_tol", NF_RESULT_NUMBER, "-",
                                            "its tolerance", "NF_DECAY_BALANCE_TOL", -1,
                                            -1, 0},
    [NF_DECAY_RESULT_ENERGY_BALANCE_OK] = {"energy_balance_ok", NF_RESULT_BOOL, "-",
                                           "the balance within its tolerance",
                                           "energy_balance_error <= energy_balance_tol",
                                           -1, -1, 0},
    [NF_DECAY_RESULT_NETWORK_ENERGY_DROP] = {"network_energy_drop", NF_RESULT_NUMBER,
                                             "force*length",
                                             "the network's energy released by the decay",
                                             "nf_decay_result.U_net_drop", -1, -1, 0},
    [NF_DECAY_RESULT_U_INTACT] = {"U_intact", NF_RESULT_NUMBER, "force*length",
                                  "network energy at h_c, the strand intact",
                                  "nf_decay_result.U_intact", -1, -1, 0},
    [NF_DECAY_RESULT_U_CUT] = {"U_cut", NF_RESULT_NUMBER, "force*length",
                               "network energy at h_c, the strand cut and relaxed",
                               "nf_decay_result.U_cut", -1, -1, 0},
    [NF_DECAY_RESULT_U_RELEASE_DIRECT] =
        {"U_release_direct", NF_RESULT_NUMBER, "force*length",
         "U_intact - U_cut: the release computed directly",
         "nf_decay_result.U_release_direct", -1, -1, 0},
    [NF_DECAY_RESULT_U_STRAND_AT_H_C] = {"u_strand_at_h_c", NF_RESULT_NUMBER,
                                         "force*length",
                                         "the bridging strand's energy at h_c",
                                         "nf_decay_result.u_start", -1, -1, 0},
    [NF_DECAY_RESULT_L_START_OVER_LF] = {"L_start_over_Lf", NF_RESULT_NUMBER, "-",
                                         "its length at h_c / L_f",
                                         "nf_decay_result.L_start / L_f", -1, -1, 0},
    [NF_DECAY_RESULT_F_START_OVER_FF] = {"f_start_over_ff", NF_RESULT_NUMBER, "-",
                                         "its force at h_c / f_f",
                                         "nf_decay_result.f_start / f_f", -1, -1, 0},
    [NF_DECAY_RESULT_DISTANCE_LAST_OVER_LF] = {"distance_last_over_Lf", NF_RESULT_NUMBER,
                                               "-", "the last end distance / L_f",
                                               "nf_decay_result.D_last / L_f", -1, -1, 0},
    [NF_DECAY_RESULT_FORCE_LAST_OVER_FF] = {"force_last_over_ff", NF_RESULT_NUMBER, "-",
                                            "the last spring force / f_f",
                                            "nf_decay_result.F_last / f_f", -1, -1, 0},
    [NF_DECAY_RESULT_STRETCH_MAX_OTHER] = {"stretch_max_other", NF_RESULT_NUMBER, "-",
                                           "longest other strand / L_f during the decay",
                                           "nf_decay_result.stretch_max_other", -1, -1,
                                           0},
    [NF_DECAY_RESULT_STEPS] = {"steps", NF_RESULT_INTEGER, "-",
                               "accepted steps of the spring's rest length",
                               "nf_decay_result.steps", -1, -1, 0},
    [NF_DECAY_RESULT_REJECTED_STEPS] = {"rejected_steps", NF_RESULT_INTEGER, "-",
                                        "steps cut after a failure",
                                        "nf_decay_result.rejected", -1, -1, 0},
    [NF_DECAY_RESULT_NEWTON_ITERATIONS] = {"newton_iterations", NF_RESULT_INTEGER, "-",
                                           "Newton iterations of the decay",
                                           "nf_decay_result.stats.newton_iterations", -1,
                                           -1, 0},
    [NF_DECAY_RESULT_FACTORIZATIONS] = {"factorizations", NF_RESULT_INTEGER, "-",
                                        "numeric factorisations of the decay",
                                        "nf_decay_result.stats.factorizations", -1, -1,
                                        0},
    [NF_DECAY_RESULT_DECAY_WALL_TIME_S] = {"decay_wall_time_s", NF_RESULT_NUMBER, "s",
                                           "wall time of the decay",
                                           "nf_decay_result.wall_time_s", -1, -1,
                                           NF_RESULT_CLOCK},
    [NF_DECAY_RESULT_DECAY_SOLVER] = {"decay_solver", NF_RESULT_OBJECT, "-",
                                      "the decay's work counters and timings (the solver "
                                      "counters without the loading's)",
                                      "nf_decay_result.stats", -1, -1, 0},
    [NF_DECAY_RESULT_CRITICAL_STRAND] = {"critical_strand", NF_RESULT_INTEGER, "-",
                                         "index of the bridging strand",
                                         "nf_decay_result.strand", -1, -1, 0},
    [NF_DECAY_RESULT_GAMMA0] =
        {NULL, NF_RESULT_NUMBER, NULL, NULL,
         "nf_puretest_result.gamma0 (the pure-shear test of the case)", NF_RESULT_GAMMA0,
         -1, 0},
    [NF_DECAY_RESULT_M] = {NULL, NF_RESULT_NUMBER, NULL, NULL, "nf_puretest_result.M",
                           NF_RESULT_M, -1, 0},
    [NF_DECAY_RESULT_H_C_OVER_H0] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                     "nf_puretest_result.h_c_over_h0",
                                     NF_RESULT_H_C_OVER_H0, -1, 0},
    [NF_DECAY_RESULT_LAKE_THOMAS_RATIO] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                           "nf_puretest_result.lake_thomas_ratio",
                                           NF_RESULT_LAKE_THOMAS_RATIO, -1, 0},
    [NF_DECAY_RESULT_NODES] = {NULL, NF_RESULT_INTEGER, NULL, NULL,
                               "nf_puretest_result.nodes", NF_RESULT_NODES, -1, 0},
    [NF_DECAY_RESULT_STRANDS] = {NULL, NF_RESULT_INTEGER, NULL, NULL,
                                 "nf_puretest_result.strands", NF_RESULT_STRANDS, -1, 0},
    [NF_DECAY_RESULT_PURETEST_WALL_TIME_S] = {"puretest_wall_time_s", NF_RESULT_NUMBER,
                                              NULL, "wall time of the pure-shear test",
                                              "nf_puretest_result.wall_time_s",
                                              NF_RESULT_WALL_TIME_S, -1, NF_RESULT_CLOCK},
};
const nf_field_block nf_decay_block = {"results",
                                       "`results` of `netfrac decay`'s `results.json`",
                                       nf_decay_fields, NF_DECAY_RESULT_COUNT};

static const nf_block_field nf_fit_fields[NF_FIT_COUNT] = {
    [NF_FIT_ALPHA] =
        {"alpha", NF_RESULT_NUMBER, "-",
         "alpha of gamma0/M = alpha f_f L_f: least squares in log space, slope 1",
         "nf_fit_result.alpha", -1, -1, 0},
    [NF_FIT_R2] = {"r2", NF_RESULT_NUMBER, "-", "R^2 of that fit", "nf_fit_result.r2", -1,
                   -1, 0},
    [NF_FIT_N] = {"n", NF_RESULT_INTEGER, "-", "cases fitted", "nf_fit_result.n", -1, -1,
                  0},
    [NF_FIT_MAX_REL_DEV] = {"max_rel_dev", NF_RESULT_NUMBER, "-",
                            "largest relative deviation of a case from the fit",
                            "nf_fit_result.max_rel_dev", -1, -1, 0},
    [NF_FIT_ALPHA_LS] = {"alpha_ls", NF_RESULT_NUMBER, "-",
                         "alpha by linear least squares", "nf_fit_result.alpha_ls", -1,
                         -1, 0},
    [NF_FIT_R2_LS] = {"r2_ls", NF_RESULT_NUMBER, "-", "R^2 of that fit",
                      "nf_fit_result.r2_ls", -1, -1, 0},
    [NF_FIT_SLOPE_LOG] = {"slope_log", NF_RESULT_NUMBER, "-",
                          "free slope of log(gamma0/M) on log(f_f L_f)",
                          "nf_fit_result.slope_log", -1, -1, 0},
    [NF_FIT_R2_SLOPE] = {"r2_slope", NF_RESULT_NUMBER, "-", "R^2 of that fit",
                         "nf_fit_result.r2_slope", -1, -1, 0},
    [NF_FIT_RATIO_MEAN] = {"ratio_mean", NF_RESULT_NUMBER, "-",
                           "mean of the cases' alpha", "nf_fit_result.ratio_mean", -1, -1,
                           0},
    [NF_FIT_RATIO_SD] = {"ratio_sd", NF_RESULT_NUMBER, "-", "their standard deviation",
                         "nf_fit_result.ratio_sd", -1, -1, 0},
    [NF_FIT_N_LOOP] = {NULL, NF_RESULT_INTEGER, NULL, NULL, "nf_fit_lattice.n_loop", -1,
                       NF_COLUMN_N_LOOP, 0},
    [NF_FIT_ALPHA_OVER_N_LOOP_MINUS_2] = {"alpha_over_n_loop_minus_2", NF_RESULT_NUMBER,
                                          "-", "alpha / (n_loop - 2)",
                                          "nf_fit_result.alpha / (n_loop - 2)", -1, -1,
                                          0},
    [NF_FIT_LOOP_FIT_C] = {"loop_fit_c", NF_RESULT_NUMBER, "-",
                           "c of alpha = c (n_loop - 2) over the lattices",
                           "nf_fit_loop.c", -1, -1, 0},
    [NF_FIT_LOOP_FIT_R2] = {"loop_fit_r2", NF_RESULT_NUMBER, "-", "R^2 of that fit",
                            "nf_fit_loop.r2", -1, -1, 0},
    [NF_FIT_LAKE_THOMAS_RATIO_MIN] = {"lake_thomas_ratio_min", NF_RESULT_NUMBER, "-",
                                      "smallest lake_thomas_ratio of the cases",
                                      "nf_fit_lattice.lt_min", -1, -1, 0},
    [NF_FIT_LAKE_THOMAS_RATIO_MEAN] = {"lake_thomas_ratio_mean", NF_RESULT_NUMBER, "-",
                                       "its mean", "nf_fit_lattice.lt_mean", -1, -1, 0},
    [NF_FIT_LAKE_THOMAS_RATIO_MAX] = {"lake_thomas_ratio_max", NF_RESULT_NUMBER, "-",
                                      "its largest", "nf_fit_lattice.lt_max", -1, -1, 0},
    [NF_FIT_K2_OVER_K1_MIN] = {"K2_over_K1_min", NF_RESULT_NUMBER, "-",
                               "smallest K2/K1 of the cases",
                               "nf_fit_lattice.K2_over_K1_min", -1, -1, 0},
    [NF_FIT_K2_OVER_K1_MAX] = {"K2_over_K1_max", NF_RESULT_NUMBER, "-",
                               "largest K2/K1 of the cases",
                               "nf_fit_lattice.K2_over_K1_max", -1, -1, 0},
    [NF_FIT_CASES] = {"cases", NF_RESULT_ARRAY, "-",
                      "the cases of the lattice, each an object of the fields below",
                      "nf_fit_data.p", -1, -1, 0},
};
const nf_field_block nf_fit_block = {
    NULL, "`netfrac fit --json`: an object per lattice (keyed by its name)",
    nf_fit_fields, NF_FIT_COUNT};

static const nf_block_field nf_fit_case_fields[NF_FIT_CASE_COUNT] = {
    [NF_FIT_CASE_ID] = {NULL, NF_RESULT_STRING, NULL, NULL, "nf_fit_point.id", -1,
                        NF_COLUMN_ID, 0},
    [NF_FIT_CASE_F_F] = {NULL, NF_RESULT_NUMBER, NULL, NULL, "nf_fit_point.f_f", -1,
                         NF_COLUMN_F_F, 0},
    [NF_FIT_CASE_L_F] = {NULL, NF_RESULT_NUMBER, NULL, NULL, "nf_fit_point.L_f", -1,
                         NF_COLUMN_L_F, 0},
    [NF_FIT_CASE_K2_OVER_K1] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                "nf_fit_point.K2_over_K1", -1, NF_COLUMN_K2_OVER_K1, 0},
    [NF_FIT_CASE_GAMMA0_OVER_M] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                   "nf_fit_point.gamma0_over_M", NF_RESULT_GAMMA0_OVER_M,
                                   -1, 0},
    [NF_FIT_CASE_ALPHA] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                           "nf_fit_point.gamma0_over_M / (f_f L_f)", NF_RESULT_ALPHA, -1,
                           0},
    [NF_FIT_CASE_LAKE_THOMAS_RATIO] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                       "nf_fit_point.lake_thomas_ratio",
                                       NF_RESULT_LAKE_THOMAS_RATIO, -1, 0},
};
const nf_field_block nf_fit_case_block = {
    "cases", "`netfrac fit --json`: a case of a lattice's `cases`", nf_fit_case_fields,
    NF_FIT_CASE_COUNT};

static const nf_block_field nf_identify_input_fields[NF_IDENTIFY_INPUT_COUNT] = {
    [NF_IDENTIFY_INPUT_CURVE] = {"curve", NF_RESULT_STRING, "-",
                                 "the curve file as given", "CURVE.csv", -1, -1, 0},
    [NF_IDENTIFY_INPUT_ROWS] = {"rows", NF_RESULT_INTEGER, "-", "its rows",
                                "nf_measured.n", -1, -1, 0},
    [NF_IDENTIFY_INPUT_H0] = {"h0", NF_RESULT_NUMBER, "length", "sample height at rest",
                              "--h0, or the curve's first h", -1, -1, 0},
    [NF_IDENTIFY_INPUT_W0] = {"w0", NF_RESULT_NUMBER, "length",
                              "sample width (1: the force is per unit width)",
                              "--w0 (default 1)", -1, -1, 0},
    [NF_IDENTIFY_INPUT_LENGTH_UNIT] = {"length_unit", NF_RESULT_NUMBER, "-",
                                       "factor: curve length unit -> case length unit",
                                       "--length-unit", -1, -1, 0},
    [NF_IDENTIFY_INPUT_FORCE_UNIT] = {"force_unit", NF_RESULT_NUMBER, "-",
                                      "factor: curve force unit -> case force unit",
                                      "--force-unit", -1, -1, 0},
    [NF_IDENTIFY_INPUT_LAMBDA_MAX] = {"lambda_max", NF_RESULT_NUMBER, "-",
                                      "largest stretch h/h0 of the curve", "the last row",
                                      -1, -1, 0},
    [NF_IDENTIFY_INPUT_MODEL] =
        {"model", NF_RESULT_STRING, "-",
         "what the curve is fitted with: the unit cell or the finite sample", "--model",
         -1, -1, 0},
};
const nf_field_block nf_identify_input_block = {
    "input", "`input` of `netfrac identify`'s `identify.json`: the measured curve",
    nf_identify_input_fields, NF_IDENTIFY_INPUT_COUNT};

static const nf_block_field nf_identify_fields[NF_IDENTIFY_COUNT] = {
    [NF_IDENTIFY_LAW] = {"law", NF_RESULT_STRING, "-", "the law fitted: mfjc",
                         "identify.c", -1, -1, 0},
    [NF_IDENTIFY_RESIDUAL] = {"residual", NF_RESULT_STRING, "-", "the residual minimised",
                              "identify.c", -1, -1, 0},
    [NF_IDENTIFY_K1] = {"K1", NF_RESULT_NUMBER, "force", "m-FJC entropic force",
                        "nf_identify_result.K1", -1, -1, 0},
    [NF_IDENTIFY_K1_SD] = {"K1_sd", NF_RESULT_NUMBER, "force", "its standard error",
                           "nf_identify_result.K1_sd", -1, -1, 0},
    [NF_IDENTIFY_K2] = {"K2", NF_RESULT_NUMBER, "force", "m-FJC stretching force",
                        "nf_identify_result.K2", -1, -1, 0},
    [NF_IDENTIFY_K2_SD] = {"K2_sd", NF_RESULT_NUMBER, "force", "its standard error",
                           "nf_identify_result.K2_sd", -1, -1, 0},
    [NF_IDENTIFY_LX] = {"Lx", NF_RESULT_NUMBER, "length", "m-FJC crossover length",
                        "nf_identify_result.Lx", -1, -1, 0},
    [NF_IDENTIFY_LX_SD] = {"Lx_sd", NF_RESULT_NUMBER, "length", "its standard error",
                           "nf_identify_result.Lx_sd", -1, -1, 0},
    [NF_IDENTIFY_K2_OVER_K1] = {"K2_over_K1", NF_RESULT_NUMBER, "-", "K2/K1",
                                "nf_identify_result.K2 / K1", -1, -1, 0},
    [NF_IDENTIFY_RMS_REL] = {"rms_rel", NF_RESULT_NUMBER, "-", "rms of the residual",
                             "nf_identify_result.rms_rel", -1, -1, 0},
    [NF_IDENTIFY_MAX_REL] = {"max_rel", NF_RESULT_NUMBER, "-", "largest residual",
                             "nf_identify_result.max_rel", -1, -1, 0},
    [NF_IDENTIFY_R2] = {"r2", NF_RESULT_NUMBER, "-", "R^2 of the fit",
                        "nf_identify_result.r2", -1, -1, 0},
    [NF_IDENTIFY_ITERATIONS] = {"iterations", NF_RESULT_INTEGER, "-",
                                "least-squares iterations",
                                "nf_identify_result.lsq.iterations", -1, -1, 0},
    [NF_IDENTIFY_STARTS] = {"starts", NF_RESULT_INTEGER, "-", "starting points tried",
                            "nf_identify_result.starts", -1, -1, 0},
};
const nf_field_block nf_identify_block = {
    "identified", "`identified` of `identify.json`: the m-FJC law fitted to the curve",
    nf_identify_fields, NF_IDENTIFY_COUNT};

static const nf_block_field nf_identify_cell_fields[NF_IDENTIFY_CELL_COUNT] = {
    [NF_IDENTIFY_CELL_K1] = {"K1", NF_RESULT_NUMBER, "force", "m-FJC entropic force",
                             "nf_identify_result.K1 (unit cell)", -1, -1, 0},
    [NF_IDENTIFY_CELL_K2] = {"K2", NF_RESULT_NUMBER, "force", "m-FJC stretching force",
                             "nf_identify_result.K2 (unit cell)", -1, -1, 0},
    [NF_IDENTIFY_CELL_LX] = {"Lx", NF_RESULT_NUMBER, "length", "m-FJC crossover length",
                             "nf_identify_result.Lx (unit cell)", -1, -1, 0},
    [NF_IDENTIFY_CELL_RMS_REL] = {"rms_rel", NF_RESULT_NUMBER, "-", "rms of the residual",
                                  "nf_identify_result.rms_rel (unit cell)", -1, -1, 0},
};
const nf_field_block nf_identify_cell_block = {
    "identified_on_unit_cell",
    "`identified_on_unit_cell` of `identify.json` (fitted on the finite sample): the "
    "unit cell's fit it started from",
    nf_identify_cell_fields, NF_IDENTIFY_CELL_COUNT};

static const nf_block_field nf_identify_check_fields[NF_IDENTIFY_CHECK_COUNT] = {
    [NF_IDENTIFY_CHECK_LAYERS] = {"layers", NF_RESULT_INTEGER, "-",
                                  "sample height in layers", "network.layers", -1, -1, 0},
    [NF_IDENTIFY_CHECK_OUTCOME] =
        {"outcome", NF_RESULT_STRING, "-",
         "reached: the sample was loaded to the curve's last stretch; no answer",
         "the un-notched run", -1, -1, 0},
    [NF_IDENTIFY_CHECK_MESSAGE] = {"message", NF_RESULT_STRING, "-",
                                   "the run's outcome in words", "the un-notched run", -1,
                                   -1, 0},
    [NF_IDENTIFY_CHECK_RMS_REL_VS_MEASURED] = {"rms_rel_vs_measured", NF_RESULT_NUMBER,
                                               "-",
                                               "rms of (s_sample - s_measured) / max s",
                                               "the un-notched run, the curve", -1, -1,
                                               0},
    [NF_IDENTIFY_CHECK_MAX_REL_VS_MEASURED] = {"max_rel_vs_measured", NF_RESULT_NUMBER,
                                               "-", "largest of it",
                                               "the un-notched run, the curve", -1, -1,
                                               0},
    [NF_IDENTIFY_CHECK_RMS_REL_VS_CELL] = {"rms_rel_vs_cell", NF_RESULT_NUMBER, "-",
                                           "rms of (s_sample - s_cell) / max s",
                                           "the un-notched run, the unit cell", -1, -1,
                                           0},
};
const nf_field_block nf_identify_check_block = {
    "sample_check",
    "`sample_check` of `identify.json` (`--check-sample`): the finite sample with the "
    "identified law",
    nf_identify_check_fields, NF_IDENTIFY_CHECK_COUNT};

static const nf_block_field nf_prediction_fields[NF_PREDICTION_COUNT] = {
    [NF_PREDICTION_LATTICE] = {"lattice", NF_RESULT_STRING, "-", "the lattice",
                               "network.lattice", -1, -1, 0},
    [NF_PREDICTION_M] = {"M", NF_RESULT_NUMBER, "1/length (3D: 1/length^2)",
                         "strands crossing the crack plane per unit section",
                         "--M, or the lattice's closed form", -1, -1, 0},
    [NF_PREDICTION_M_SOURCE] = {"M_source", NF_RESULT_STRING, "-",
                                "where M is from: --M or lattice closed form",
                                "nf_prediction.M_given", -1, -1, 0},
    [NF_PREDICTION_K2_OVER_K1] = {"K2_over_K1", NF_RESULT_NUMBER, "-",
                                  "m-FJC K2/K1 of the strand (null: other laws)",
                                  "nf_prediction.K2_over_K1", -1, -1, 0},
    [NF_PREDICTION_ALPHA] = {"alpha", NF_RESULT_NUMBER, "-",
                             "alpha of the measured table at K2/K1",
                             "nf_prediction.alpha", -1, -1, 0},
    [NF_PREDICTION_ALPHA_SPREAD] = {"alpha_spread", NF_RESULT_NUMBER, "-",
                                    "its uncertainty", "nf_prediction.alpha_spread", -1,
                                    -1, 0},
    [NF_PREDICTION_ALPHA_BASIS] = {"alpha_basis", NF_RESULT_STRING, "-",
                                   "how alpha was taken from the table",
                                   "nf_predict_basis_name(nf_prediction.basis)", -1, -1,
                                   0},
    [NF_PREDICTION_ALPHA_SOURCE] = {"alpha_source", NF_RESULT_STRING, "-",
                                    "where the table is", "predict.c", -1, -1, 0},
    [NF_PREDICTION_TABLE_STRETCH_F] = {"table_stretch_f", NF_RESULT_NUMBER, "-",
                                       "stretch_f of the table's runs",
                                       "NF_PREDICT_TABLE_STRETCH_F", -1, -1, 0},
    [NF_PREDICTION_TABLE_LX_OVER_LF] = {"table_Lx_over_Lf", NF_RESULT_NUMBER, "-",
                                        "Lx/L_f of the table's runs",
                                        "NF_PREDICT_TABLE_LX_OVER_LF", -1, -1, 0},
    [NF_PREDICTION_STRAND_STRETCH_F] = {"strand_stretch_f", NF_RESULT_NUMBER, "-",
                                        "L_f/L0 of the strand", "nf_strand_info.L_f / L0",
                                        -1, -1, 0},
    [NF_PREDICTION_STRAND_LX_OVER_LF] = {"strand_Lx_over_Lf", NF_RESULT_NUMBER, "-",
                                         "Lx/L_f of the strand (null: other laws)",
                                         "nf_strand_info.Lx / L_f", -1, -1, 0},
    [NF_PREDICTION_OUTSIDE_TABLE_CONDITIONS] =
        {"outside_table_conditions", NF_RESULT_STRING, "-",
         "\"true\" if the strand is not of the table's conditions, else \"false\"",
         "the two pairs above", -1, -1, 0},
    [NF_PREDICTION_GAMMA0] = {"gamma0", NF_RESULT_NUMBER, "force/length",
                              "predicted gamma0 = alpha M f_f L_f",
                              "nf_prediction.gamma0", -1, -1, 0},
    [NF_PREDICTION_GAMMA0_LO] = {"gamma0_lo", NF_RESULT_NUMBER, "force/length",
                                 "its lower end (alpha - spread)",
                                 "nf_prediction.gamma0_lo", -1, -1, 0},
    [NF_PREDICTION_GAMMA0_HI] = {"gamma0_hi", NF_RESULT_NUMBER, "force/length",
                                 "its upper end (alpha + spread)",
                                 "nf_prediction.gamma0_hi", -1, -1, 0},
    [NF_PREDICTION_GAMMA0_LAKE_THOMAS] = {"gamma0_lake_thomas", NF_RESULT_NUMBER,
                                          "force/length",
                                          "Lake-Thomas gamma0 = M U_strand",
                                          "nf_prediction.gamma0_LT", -1, -1, 0},
    [NF_PREDICTION_RATIO_TO_LAKE_THOMAS] = {"ratio_to_lake_thomas", NF_RESULT_NUMBER, "-",
                                            "gamma0 / gamma0_lake_thomas",
                                            "nf_prediction.ratio_to_LT", -1, -1, 0},
};
const nf_field_block nf_prediction_block = {
    "prediction", "`prediction` of `netfrac predict`'s `predict.json`",
    nf_prediction_fields, NF_PREDICTION_COUNT};

static const nf_block_field nf_simulation_fields[NF_SIMULATION_COUNT] = {
    [NF_SIMULATION_GAMMA0] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                              "nf_puretest_result.gamma0", NF_RESULT_GAMMA0, -1, 0},
    [NF_SIMULATION_ALPHA] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                             "nf_puretest_result.alpha", NF_RESULT_ALPHA, -1, 0},
    [NF_SIMULATION_H_C_OVER_H0] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                   "nf_puretest_result.h_c_over_h0",
                                   NF_RESULT_H_C_OVER_H0, -1, 0},
    [NF_SIMULATION_LAKE_THOMAS_RATIO] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                         "nf_puretest_result.lake_thomas_ratio",
                                         NF_RESULT_LAKE_THOMAS_RATIO, -1, 0},
    [NF_SIMULATION_LAYERS] = {"layers", NF_RESULT_INTEGER, "-", "sample height in layers",
                              "network.layers", -1, -1, 0},
    [NF_SIMULATION_NODES] = {NULL, NF_RESULT_INTEGER, NULL, NULL,
                             "nf_puretest_result.nodes", NF_RESULT_NODES, -1, 0},
    [NF_SIMULATION_WALL_TIME_S] = {NULL, NF_RESULT_NUMBER, NULL, NULL,
                                   "nf_puretest_result.wall_time_s",
                                   NF_RESULT_WALL_TIME_S, -1, NF_RESULT_CLOCK},
    [NF_SIMULATION_OUTCOME] = {NULL, NF_RESULT_STRING, NULL, NULL,
                               "nf_outcome_name(nf_puretest_result.outcome)",
                               NF_RESULT_OUTCOME, -1, 0},
    [NF_SIMULATION_GAMMA0_OVER_PREDICTED] =
        {"gamma0_over_predicted", NF_RESULT_NUMBER, "-",
         "simulated gamma0 / predicted gamma0",
         "nf_puretest_result.gamma0 / nf_prediction.gamma0", -1, -1, 0},
};
const nf_field_block nf_simulation_block = {
    "simulation", "`simulation` of `predict.json` (`--simulate`): the run of the case",
    nf_simulation_fields, NF_SIMULATION_COUNT};

/* ---- rows ------------------------------------------------------------------- */

nf_block_field nf_block_field_of(const nf_field_block *b, int j) {
    nf_block_field f = b->fields[j];
    const char *name = NULL, *unit = NULL, *meaning = NULL;
    if (f.run >= 0) {
        const nf_result_field *r = &nf_result_fields[f.run];
        name = r->name, unit = r->unit, meaning = r->meaning;
    } else if (f.column >= 0) {
        nf_sweep_column c = nf_sweep_column_of((nf_column_id)f.column);
        name = c.name, unit = c.unit, meaning = c.meaning;
    }
    if (!f.name) f.name = name;
    if (!f.unit) f.unit = unit;
    if (!f.meaning) f.meaning = meaning;
    return f;
}

const char *nf_block_field_name(const nf_field_block *b, int j) {
    return nf_block_field_of(b, j).name;
}

/* ---- the writer --------------------------------------------------------------- */

nf_field_writer nf_fields_begin(void *obj, const nf_field_block *b, int *oom) {
    nf_field_writer w = {obj, b, 0, oom};
    if (!obj) *oom = 1;
    return w;
}

nf_field_writer nf_fields_open(void *parent, const nf_field_block *b, int *oom) {
    cJSON *o = parent ? cJSON_AddObjectToObject((cJSON *)parent, b->key) : NULL;
    return nf_fields_begin(o, b, oom);
}

const char *nf_fields_take(nf_field_writer *w, int j, nf_result_type t) {
    if (j < w->next || j >= w->b->n || w->b->fields[j].type != t) {
        *w->oom = 1; /* not the table's order or type */
        return NULL;
    }
    w->next = j + 1;
    return nf_block_field_name(w->b, j);
}

void nf_fields_num(nf_field_writer *w, int j, double v) {
    const char *name = nf_fields_take(w, j, NF_RESULT_NUMBER);
    if (name) nf_io_json_num(w->obj, name, v, w->oom);
}

void nf_fields_int(nf_field_writer *w, int j, int64_t v) {
    const char *name = nf_fields_take(w, j, NF_RESULT_INTEGER);
    if (name) nf_io_json_int(w->obj, name, v, w->oom);
}

void nf_fields_str(nf_field_writer *w, int j, const char *v) {
    const char *name = nf_fields_take(w, j, NF_RESULT_STRING);
    if (name) nf_io_json_str(w->obj, name, v, w->oom);
}

void nf_fields_bool(nf_field_writer *w, int j, int v) {
    const char *name = nf_fields_take(w, j, NF_RESULT_BOOL);
    if (name && (!w->obj || !cJSON_AddBoolToObject((cJSON *)w->obj, name, v)))
        *w->oom = 1;
}

void nf_fields_run(nf_field_writer *w, int j, const nf_case *c,
                   const nf_puretest_result *r) {
    int run = j >= 0 && j < w->b->n ? w->b->fields[j].run : -1;
    const char *name = run >= 0 ? nf_fields_take(w, j, nf_result_fields[run].type) : NULL;
    if (run < 0) *w->oom = 1;
    if (name && w->obj) nf_results_add_as(w->obj, name, (nf_result_id)run, c, r, w->oom);
}

/* ---- the tables for the docs --------------------------------------------------- */

static const nf_field_block *const blocks[] = {
    &nf_derived_block,       &nf_decay_block,          &nf_fit_block,
    &nf_fit_case_block,      &nf_identify_input_block, &nf_identify_block,
    &nf_identify_cell_block, &nf_identify_check_block, &nf_prediction_block,
    &nf_simulation_block,
};

void nf__results_print_blocks(FILE *fp, const char *head) {
    for (size_t i = 0; i < sizeof blocks / sizeof *blocks; i++) {
        const nf_field_block *b = blocks[i];
        fprintf(fp, "\n%s:\n\n%s", b->doc, head);
        for (int j = 0; j < b->n; j++) {
            nf_block_field f = nf_block_field_of(b, j);
            fprintf(fp, "| `%s` | %s | %s | %s%s | %s |\n", f.name,
                    nf_result_type_name(f.type), f.unit, f.meaning,
                    (f.flags & NF_RESULT_CLOCK) ? " (differs from run to run)" : "",
                    f.source);
        }
    }
}
