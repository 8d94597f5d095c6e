/* The C interface of multigrain: the exact solutions of the analytic library and the error
 * norms of `multigrain check`, for codes in C and Fortran (through iso_c_binding; see
 * examples/fortran/). Every function returns 0 on success; on failure non-zero, and
 * mg_last_error() says why (the parameter, the value and the allowed range). Thread-safe: the
 * last error is per thread. */
#ifndef MULTIGRAIN_MULTIGRAIN_H
#define MULTIGRAIN_MULTIGRAIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Evaluates column `column` (as `multigrain analytic PROBLEM` names its CSV columns: "v_g",
 * "rho_d2", ...) of problem `problem` at time t on the n positions x, into out[n]. `params` holds
 * the parameters as on the command line without "--", separated by spaces: "K=1000 amp=1e-4"
 * (lists with commas: "K=1,10"); NULL or "" for the defaults. */
int mg_analytic_evaluate(const char* problem, const char* params, double t, const double* x,
                         size_t n, const char* column, double* out);

/* The particle averages of |simulated - exact| (L1), its root mean square (L2) and its maximum
 * (Linf) over n > 0 values; a non-finite value is an error, never a norm. */
int mg_error_norms(const double* simulated, const double* exact, size_t n, double* l1, double* l2,
                   double* linf);

/* The message of this thread's last failure ("" if none). */
const char* mg_last_error(void);

#ifdef __cplusplus
}
#endif

#endif
