/* hoplite — whole-file reading and atomic output files: the one implementation every
 * reader and writer of the library uses (netlists, Hopsan models, validation cases,
 * tables, batch plans and records, measured data, results, reports).
 *
 * Reading takes regular files only: a folder, FIFO, device or socket is refused without
 * blocking (a FIFO is never waited on, /dev/zero never read forever), and the size is
 * checked against the caller's limit before anything is read. Writing replaces a regular
 * file atomically (a reader never sees it half-written, a failed write leaves the old file),
 * and writes through what is not a regular file: a symbolic link is followed (the file it
 * names is replaced), a device or FIFO is written in place.
 */
#ifndef HOPLITE_FILES_H
#define HOPLITE_FILES_H

#include <stddef.h>
#include <stdio.h>

#include "api.h"
#include "status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------- reading ---- */

typedef enum hl_file_fail {
    HL_FILE_OK = 0,
    HL_FILE_OPEN,        /* open() failed: err */
    HL_FILE_STAT,        /* fstat() failed: err */
    HL_FILE_NOT_REGULAR, /* a folder, FIFO, device or socket */
    HL_FILE_TOO_BIG,     /* more than the limit: size, or 0 when it grew past it while read */
    HL_FILE_READ,        /* read() failed: err */
    HL_FILE_NOMEM
} hl_file_fail;

typedef struct hl_file_error {
    hl_file_fail fail;
    int err;                 /* errno of HL_FILE_OPEN, _STAT, _READ */
    unsigned long long size; /* HL_FILE_TOO_BIG: the size fstat() gave; 0: grew while read */
} hl_file_error;

/* Read the whole regular file `path`, at most max bytes (0: no limit), into a malloc'd
 * buffer *out (caller frees) with a NUL after its *len bytes. At most one byte past max is
 * read, so a file that grows while it is read is caught. Returns HL_OK; or HL_ERR_IO,
 * HL_ERR_LIMIT or HL_ERR_NOMEM with *out NULL and *e (e may be NULL) saying what failed.
 * Writes no message: the caller words it, or has hl_file_report word it. */
HL_API hl_status hl_file_read(const char *path, size_t max, char **out, size_t *len,
                              hl_file_error *e);
/* The same, and the identity of the file read (device and inode, from the open file: for
 * readers that detect a file including itself), in id[0] and id[1]. */
HL_API hl_status hl_file_read_id(const char *path, size_t max, char **out, size_t *len,
                                 hl_file_error *e, unsigned long long id[2]);

/* The usual message for a failure of hl_file_read, at w, about `what` ("netlist",
 * "batch plan") at `path`; `limit` is the hl_limit_id (hoplite/limits.h) whose option
 * raises max. Adds one error to d and returns the status the failure has:
 *   cannot open WHAT 'PATH': <reason>            cannot read WHAT 'PATH': <reason>
 *   cannot read WHAT 'PATH': not a regular file   out of memory reading WHAT 'PATH'
 *   WHAT 'PATH' is N bytes, more than the limit of 64 MiB; raise it with --limit ...  */
HL_API hl_status hl_file_report(hl_diag *d, hl_where w, const char *what, const char *path,
                                const hl_file_error *e, size_t max, int limit);

/* --------------------------------------------------------- atomic output files ---- */

/* An output file (docs/robustness.md, "Outputs"):
 *   - a regular file (or a new one) is written to "<file>.tmp.<pid>" in the same folder and
 *     renamed over it only by hl_out_commit() after fflush + fsync, so a reader never sees
 *     a half-written file and a failed write leaves the old file untouched (no_sync: no
 *     fsync of the file and its folder: still whole or absent after a kill, but a power
 *     cut may lose it; writing 8 MB costs 20 ms, its fsync 140 ms here); the new file
 *     keeps the old one's permissions (and owner, where the process may set it); a file
 *     with no write permission is refused, never replaced;
 *   - a symbolic link is followed to the file it names (which is replaced as above; the
 *     link stays);
 *   - a device or FIFO, or a link to one (/dev/null, /dev/stdout), is opened by its path
 *     and written in place: nothing is ever renamed over it;
 *   - "-" is standard output.
 * Every failure names the path and the system's reason and has status HL_ERR_WRITE (exit
 * code 4), HL_ERR_NOMEM when out of memory. */
#define HL_OUT_TMP_MARK ".tmp."
typedef struct hl_out_file {
    FILE *f;        /* write here between open and commit/abort (NULL for hl_out_open_named) */
    char *path;     /* the path as given (owned) */
    char *target;   /* the file replaced: path, or what its symbolic links name (owned) */
    char *tmp;      /* temporary path (owned), NULL when writing in place or to stdout */
    int is_stdout;
    int in_place;   /* a device, FIFO or standard output: written directly */
    const char *what; /* "output file", "netlist": the noun of the messages (static) */
    char *named;    /* hl_out_open_named: the file the caller writes by name (owned) */
    int no_sync;    /* set before the commit: rename without fsync (see below) */
    /* private */
    int named_private; /* named is a file of our own in $TMPDIR, copied at commit */
    int fd;            /* device or FIFO of a by-name writer */
    struct out_sink *sink;
    hl_diag *diag;
} hl_out_file;

/* Open the output file `path`; messages call it `what` ("output file" when NULL). On
 * failure returns HL_ERR_WRITE (or HL_ERR_NOMEM) with a message naming the path, and the
 * struct holds nothing to release. */
HL_API hl_status hl_out_open(hl_out_file *o, const char *path, const char *what, hl_diag *d);
/* The same for a writer that opens files by name itself (matio, HDF5): o->f is NULL and
 * the caller writes the whole file at o->named and closes it before hl_out_commit. For a
 * device, FIFO or standard output, o->named is a private file in $TMPDIR that the commit
 * copies there and removes. */
HL_API hl_status hl_out_open_named(hl_out_file *o, const char *path, const char *what,
                                   hl_diag *d);
/* The descriptor of the temporary file under o->f (for pwrite of a header), or -1 when
 * writing in place or to standard output. */
HL_API int hl_out_fd(const hl_out_file *o);
/* The errno of the first write to o->f that failed, 0 when none has. */
HL_API int hl_out_error(const hl_out_file *o);
/* Flush, fsync, close and rename into place. On any failure the temporary file is removed
 * and HL_ERR_WRITE returned with a message naming the path and the reason. The struct is
 * released either way. */
HL_API hl_status hl_out_commit(hl_out_file *o, hl_diag *d);
/* Close and remove the temporary file; release the struct. Safe on a zeroed struct. */
HL_API void hl_out_abort(hl_out_file *o);
/* Write n bytes of buf as the whole new content of `path` (open, write, commit). */
HL_API hl_status hl_out_write_all(const char *path, const char *what, const void *buf,
                                  size_t n, hl_diag *d);

/* I/O fault injection for tests (like hl_alloc_fail_at): the n-th output operation from
 * now on the calling thread (creating a temporary file, one block written, fsync, a mode
 * change, rename; counted from 1) fails with errno err (EIO when 0); n = 0 turns it off.
 * hl_io_count() is the number of operations counted since. */
HL_API void hl_io_fail_at(long n, int err);
HL_API long hl_io_count(void);

/* ------------------------------------------------------------- confinement ---- */

/* The folder of `file` with every symbolic link resolved ("a/b.xml" -> "/abs/a"); the
 * current directory for NULL or a name without a folder. malloc'd, NULL when the folder
 * cannot be resolved (errno says why). */
HL_API char *hl_path_real_folder(const char *file);
/* Whether `path` (relative to the current directory, or absolute) lies within the folder
 * tree `root` (as hl_path_real_folder gives it): 1 inside, 0 outside. Symbolic links are
 * resolved, so a link inside the tree to a file outside it is outside; a file that does not
 * exist is judged by its folder (so that its reader can say it is missing), and one whose
 * folder does not exist either is outside. */
HL_API int hl_path_inside(const char *root, const char *path);

/* Whether two paths name the same existing file (device and inode; "-" names none). */
HL_API int hl_same_file(const char *a, const char *b);

#ifdef __cplusplus
}
#endif
#endif
