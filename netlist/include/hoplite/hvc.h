/* hoplite netlist — Hopsan validation cases (.hvc, versions 0.1 and 0.2) and their
 * reference data, and the comparison Hopsan's validator makes (HopsanCLI
 * ModelValidation.cpp and compareVectors(); TLM_NOTES "How Hopsan checks a validation
 * case"; docs/import.md).
 *
 * A case names a model (.hmf, relative to the case file) and, for each variable to check,
 * its Hopsan name ("Volume#P1#Pressure"), the reference file and columns holding its
 * time and values, and a tolerance. Reading is as safe as the netlist reader's (no network,
 * no entities, bounded size); reference files are regular files within a size limit,
 * rows of comma-separated numbers without a header.
 */
#ifndef HOPLITE_HVC_H
#define HOPLITE_HVC_H

#include <stddef.h>

#include <hoplite/api.h>
#include <hoplite/limits.h>
#include <hoplite/status.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Hopsan's thresholds (CliUtilities.cpp compareVectors()): samples whose reference is
 * below HL_HVC_REF_ZERO or whose simulated value is below HL_HVC_SIM_ZERO in magnitude are
 * not compared; the default tolerance of a variable. */
#define HL_HVC_REF_ZERO 1e-10
#define HL_HVC_SIM_ZERO 1e-100
#define HL_HVC_DEFAULT_TOL 0.01

typedef struct hl_hvc_var {
    char *hopsan;     /* the Hopsan variable name */
    int timecol, col; /* columns of its reference data: time, values (0-based) */
    double tol;       /* |1 - sim/ref| a sample may have */
    size_t ref;       /* index into hl_hvc.refs */
} hl_hvc_var;

typedef struct hl_hvc_ref {
    char *path;           /* resolved against the case file's folder */
    size_t nrows, ncols;
    double *v;            /* nrows * ncols, row major; NULL until hl_hvc_read_refs */
} hl_hvc_ref;

typedef struct hl_hvc {
    char *path;    /* the case file, as given */
    char *version; /* "0.1" or "0.2" */
    char *model;   /* the model file, resolved against the case file's folder */
    hl_hvc_var *vars;
    size_t nvars;
    hl_hvc_ref *refs; /* distinct reference files, in order of first use */
    size_t nrefs;
} hl_hvc;

/* Read the case file `path` into *c (zeroed first; free with hl_hvc_free, also after a
 * failure). Limits (NULL: defaults): the file size limit bounds the case file. Every
 * problem goes to d with the file and line; HL_ERR_IO (missing, not a regular file),
 * HL_ERR_LIMIT, HL_ERR_PARSE (malformed XML, entities, not a validation case, a bad
 * number, no variables). */
HL_API hl_status hl_hvc_read(const char *path, const hl_limits *lim, hl_hvc *c, hl_diag *d);
/* Read the reference data of every reference file of c (limit ref-size each). */
HL_API hl_status hl_hvc_read_refs(hl_hvc *c, const hl_limits *lim, hl_diag *d);
/* Read one reference file (r->path) into r: at most max bytes (0: the default limit). */
HL_API hl_status hl_hvc_read_ref(hl_hvc_ref *r, size_t max, hl_diag *d);
HL_API void hl_hvc_free(hl_hvc *c);

/* How one variable compares with its reference. */
typedef struct hl_hvc_result {
    int pass;             /* every compared sample within the tolerance, none non-finite */
    size_t compared;      /* samples compared */
    size_t failures;      /* of them (and non-finite ones) failing */
    size_t nonfinite;     /* simulated samples that are NaN or Inf */
    double worst_err;     /* the largest |1 - sim/ref|; -1 when none was compared */
    double worst_t, worst_sim, worst_ref; /* where it was, s; the two values */
    double first_fail_t;  /* time of the first failing sample, s; NaN when none */
} hl_hvc_result;

/* Compare variable i of c, simulated values y at times t (n samples), with its reference
 * (read by hl_hvc_read_refs): the reference, sorted by time, is interpolated linearly at
 * each sample's time and held at its first/last value outside its range; a sample fails
 * when |1 - sim/ref| > the variable's tolerance, except that samples with a reference or
 * simulated value too small to divide by are skipped (Hopsan's rule); a NaN or Inf fails.
 * HL_ERR_PARSE when the variable's columns are not in its reference data. */
HL_API hl_status hl_hvc_compare(const hl_hvc *c, size_t i, const double *t, const double *y,
                                size_t n, hl_hvc_result *r, hl_diag *d);

#ifdef __cplusplus
}
#endif
#endif
