/* hoplite studio — the HTTP server (studio.h, docs/studio.md). libmicrohttpd, one thread
 * per connection: an event stream blocks its own thread while it waits for progress. */
#include "studio.h"

#include <dirent.h>
#include <ftw.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <arpa/inet.h>
#include <netinet/in.h>

#include <cjson/cJSON.h>
#include <microhttpd.h>

#include <hoplite/batch.h>
#include <hoplite/files.h>
#include <hoplite/hmf.h>
#include <hoplite/netlist.h>
#include <hoplite/netlist_json.h>
#include <hoplite/util.h>

#include "studio_assets.h"

/* Finished runs kept for their results (the oldest finished one makes room). */
#define KEEP_RUNS 16
/* A run prepared but whose event stream never opened is dropped after this long, s. */
#define UNCLAIMED_SECONDS 30.0
/* Files listed at most, and folder depth, for the file list. */
#define LIST_MAX 4000
#define LIST_DEPTH 8

typedef enum run_state { RUN_READY, RUN_RUNNING, RUN_DONE } run_state;

typedef struct run {
    unsigned id;
    run_state state;
    int cancel;          /* set when the page's event stream went away */
    int streams;         /* event streams open on it */
    hl_model *m;
    hl_diag *d;
    pthread_t thread;
    int has_thread;
    long steps_done, steps_total;
    double time, wall, created;
    hl_status status;
    unsigned long seq;   /* bumped at every progress report */
} run;

struct hl_studio {
    struct MHD_Daemon *mhd;
    char root[PATH_MAX];  /* the served folder, resolved; the process's cwd */
    size_t rootlen;
    unsigned port;
    char token[33];
    char url[PATH_MAX + 128];
    char host_ip[32], host_name[32], origin_ip[48], origin_name[48];
    size_t max_body;
    int max_runs;
    hl_limits limits;
    hl_job *job;          /* its registry: built-in types and the command line's plug-ins */
    char *registry_json;
    char *symbols_json;   /* every type's symbol, drawn by hoplite render's code */
    const hl_draw_api *draw;
    pthread_mutex_t lock; /* models are built, read, checked and initialised under it */
    pthread_mutex_t runs_lock;
    pthread_cond_t runs_cond;
    run *runs[KEEP_RUNS];
    unsigned next_id;
    int sweeping;         /* a sweep goes on (one at a time; its workers take the run slots) */
    const char *const *plugins;
    size_t nplugins;
};

/* ------------------------------------------------------------- fork gate ---- */

/* A sweep's batch forks its workers while the studio's other requests go on. fork() copies
 * only the forking thread: a child forked while another thread is inside libxml2 (its
 * dictionary lock) could wait for that lock forever. Every request works on models under
 * the studio's model lock, so the lock is taken around every fork of the process
 * (pthread_atfork; released on both sides) and a fork waits for the library calls going
 * on, and they wait only for the fork itself. The handlers run before the unit system's
 * (registered later, they run first), in the order a request takes the two locks. One
 * studio per process holds the gate. No thread may fork while holding the model lock. */
static pthread_mutex_t *_Atomic fork_gate;
static pthread_once_t fork_gate_once = PTHREAD_ONCE_INIT;

static void gate_close(void)
{
    pthread_mutex_t *g = fork_gate;
    if (g)
        pthread_mutex_lock(g);
}

static void gate_open(void)
{
    pthread_mutex_t *g = fork_gate;
    if (g)
        pthread_mutex_unlock(g);
}

static void gate_install(void)
{
    pthread_atfork(gate_close, gate_open, gate_open);
}

/* ------------------------------------------------------------- responses ---- */

typedef struct request {
    char *body;
    size_t len, cap;
    int too_big;
    int refused; /* a response was queued at the first call */
} request;

static void secure_headers(struct MHD_Response *r)
{
    MHD_add_response_header(r, "Cache-Control", "no-store");
    MHD_add_response_header(r, "X-Content-Type-Options", "nosniff");
    MHD_add_response_header(r, "Referrer-Policy", "no-referrer");
    MHD_add_response_header(r, "X-Frame-Options", "DENY");
    MHD_add_response_header(r, "Content-Security-Policy",
                            "default-src 'self'; img-src 'self' data:; style-src 'self'; "
                            "frame-ancestors 'none'");
}

static enum MHD_Result send_buf(struct MHD_Connection *c, unsigned code, const char *mime,
                                char *buf, size_t len, enum MHD_ResponseMemoryMode mode)
{
    struct MHD_Response *r = MHD_create_response_from_buffer(len, buf, mode);
    if (!r) {
        if (mode == MHD_RESPMEM_MUST_FREE)
            free(buf);
        return MHD_NO;
    }
    MHD_add_response_header(r, "Content-Type", mime);
    secure_headers(r);
    enum MHD_Result res = MHD_queue_response(c, code, r);
    MHD_destroy_response(r);
    return res;
}

/* A JSON answer; takes j. */
static enum MHD_Result send_json(struct MHD_Connection *c, unsigned code, cJSON *j)
{
    char *text = j ? cJSON_PrintUnformatted(j) : NULL;
    cJSON_Delete(j);
    if (!text)
        return send_buf(c, 500, "text/plain", (char *)"out of memory\n", 14,
                        MHD_RESPMEM_PERSISTENT);
    return send_buf(c, code, "application/json", text, strlen(text), MHD_RESPMEM_MUST_FREE);
}

static enum MHD_Result send_error(struct MHD_Connection *c, unsigned code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static enum MHD_Result send_error(struct MHD_Connection *c, unsigned code, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "error", msg);
    return send_json(c, code, j);
}

static const char *level_name(hl_level l)
{
    return l == HL_LEVEL_ERROR ? "error" : l == HL_LEVEL_WARNING ? "warning" : "info";
}

/* The messages of d as the page shows them: each with the component it concerns, and the
 * line `hoplite check` prints. */
static cJSON *messages_json(const hl_diag *d)
{
    cJSON *a = cJSON_CreateArray();
    for (size_t i = 0; a && i < hl_diag_count(d); i++) {
        const hl_msg *m = hl_diag_get(d, i);
        char line[2048];
        hl_msg_format(m, line, sizeof line);
        cJSON *e = cJSON_CreateObject();
        cJSON_AddItemToArray(a, e);
        cJSON_AddStringToObject(e, "level", level_name(m->level));
        cJSON_AddStringToObject(e, "status", hl_status_name(m->status));
        if (m->component)
            cJSON_AddStringToObject(e, "component", m->component);
        if (m->variable)
            cJSON_AddStringToObject(e, "variable", m->variable);
        if (isfinite(m->time))
            cJSON_AddNumberToObject(e, "time", m->time);
        cJSON_AddStringToObject(e, "text", m->text ? m->text : "");
        cJSON_AddStringToObject(e, "line", line);
    }
    return a;
}

/* ---------------------------------------------------------------- security ---- */

static int same_secret(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    unsigned char diff = (unsigned char)(la != lb);
    for (size_t i = 0; i < la && i < lb; i++)
        diff |= (unsigned char)(a[i] ^ b[i]);
    return diff == 0;
}

/* The token of a request: the header, else the cookie, else (for the page itself) the
 * query argument of the printed URL. */
static int token_ok(const hl_studio *s, struct MHD_Connection *c, int page)
{
    const char *t = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "X-Hoplite-Token");
    if (!t)
        t = MHD_lookup_connection_value(c, MHD_COOKIE_KIND, "hoplite_token");
    if (!t && page)
        t = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "token");
    return t && same_secret(t, s->token);
}

static int host_ok(const hl_studio *s, struct MHD_Connection *c)
{
    const char *h = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Host");
    return h && (strcmp(h, s->host_ip) == 0 || strcmp(h, s->host_name) == 0);
}

/* No Origin (a top-level navigation, a non-browser client) or this server's own. */
static int origin_ok(const hl_studio *s, struct MHD_Connection *c)
{
    const char *o = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Origin");
    return !o || strcmp(o, s->origin_ip) == 0 || strcmp(o, s->origin_name) == 0;
}

/* A path of the page's, relative to the served folder: refused when empty, absolute, with
 * a ".." part, an empty part or a control character, or when what it names (through
 * links) is outside the folder. `create`: the file may be missing (its folder must not).
 * The checked relative path goes to out. Returns 0 with a reason in why. */
static int resolve_path(const hl_studio *s, const char *rel, int create, char *out,
                        size_t n, const char **why)
{
    *why = "the path is outside the served folder";
    size_t len = rel ? strlen(rel) : 0;
    if (len == 0 || len >= n || rel[0] == '/') {
        *why = len == 0 ? "no path given" : "the path is absolute or too long";
        return 0;
    }
    for (const char *p = rel; *p;) {
        const char *e = strchr(p, '/');
        size_t k = e ? (size_t)(e - p) : strlen(p);
        if (k == 0 || (k == 2 && p[0] == '.' && p[1] == '.') || (k == 1 && p[0] == '.'))
            return 0;
        p += k + (e != NULL);
    }
    for (const char *p = rel; *p; p++)
        if ((unsigned char)*p < 0x20)
            return 0;
    char real[PATH_MAX];
    if (!realpath(rel, real)) {
        if (errno != ENOENT || !create) {
            *why = "no such file";
            return 0;
        }
        /* a new file: its folder must resolve under the root, and the name itself must
         * not be a dangling link (it would write where the link points) */
        struct stat st;
        if (lstat(rel, &st) == 0) {
            *why = "the path is a link to nothing";
            return 0;
        }
        char dir[PATH_MAX];
        memcpy(dir, rel, len + 1);
        char *slash = strrchr(dir, '/');
        if (!slash) {
            memcpy(out, rel, len + 1);
            return 1;
        }
        *slash = '\0';
        if (!realpath(dir, real)) {
            *why = "no such folder";
            return 0;
        }
    }
    size_t rl = strlen(real);
    if (!(rl == s->rootlen && memcmp(real, s->root, rl) == 0) &&
        !(rl > s->rootlen && memcmp(real, s->root, s->rootlen) == 0 &&
          (s->rootlen == 1 || real[s->rootlen] == '/')))
        return 0;
    memcpy(out, rel, len + 1);
    return 1;
}

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && strcmp(s + a - b, tail) == 0;
}

/* ------------------------------------------------------------------- models ---- */

static hl_status model_from_body(hl_studio *s, const request *rq, const char *name,
                                 hl_diag *d, hl_model **m)
{
    hl_status st = hl_model_from_json(hl_job_registry(s->job), rq->body ? rq->body : "",
                                      rq->len, name, &s->limits.netlist, d, m);
    /* the data files its components read (tables, lookups) are under the served folder too */
    if (st == HL_OK && (st = hl_model_confine(*m, s->root)) != HL_OK) {
        hl_model_destroy(*m);
        *m = NULL;
        hl_diag_error(d, st, hl_where_none(), "out of memory");
    }
    return st;
}

/* Every file a model's subsystems come from must be under the served folder: the page's
 * document names them ("source"), and the writer and the reader follow them. */
static int sources_in(const hl_studio *s, const hl_def_system *sys, const char **bad)
{
    for (size_t i = 0; i < sys->ncomps; i++) {
        const hl_def_system *sub = sys->comps[i]->sub;
        if (!sub)
            continue;
        if (sub->source) {
            char tmp[PATH_MAX];
            const char *why;
            if (!resolve_path(s, sub->source, 0, tmp, sizeof tmp, &why)) {
                *bad = sub->source;
                return 0;
            }
        }
        if (!sources_in(s, sub, bad))
            return 0;
    }
    return 1;
}

/* sources_in as a status, the file named in d (as coming from `path`, NULL: none). */
static hl_status check_sources(const hl_studio *s, const hl_model *m, const char *path,
                               hl_diag *d)
{
    const char *bad = NULL;
    if (sources_in(s, hl_model_root_c(m), &bad))
        return HL_OK;
    return hl_diag_error(d, HL_ERR_IO, path ? hl_where_file(path, 0) : hl_where_none(),
                         "subsystem file '%s' is outside the served folder", bad);
}

static enum MHD_Result answer_open(hl_studio *s, struct MHD_Connection *c)
{
    const char *arg = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "path");
    char path[PATH_MAX];
    const char *why;
    if (!resolve_path(s, arg, 0, path, sizeof path, &why))
        return send_error(c, 403, "%s: %s", arg ? arg : "(none)", why);
    int hmf = hl_hmf_is_hmf_path(path);
    if (!hmf && !ends_with(path, ".xml"))
        return send_error(c, 403, "%s: only .xml netlists and .hmf Hopsan models open", path);
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    char *text = NULL;
    double t0 = hl_clock_seconds();
    pthread_mutex_lock(&s->lock);
    hl_registry *reg = hl_job_registry(s->job);
    /* a netlist's <plugin> elements are not loaded: plug-ins come from the command line */
    hl_status st = hmf ? hl_hmf_read_with_limits(reg, path, &s->limits.netlist, d, &m, NULL)
                       : hl_netlist_read(reg, path, &s->limits.netlist, d, &m);
    if (st == HL_OK)
        st = check_sources(s, m, path, d);
    if (st == HL_OK)
        st = hl_model_to_json(m, &text, NULL, d);
    /* the model's own layout with it: the page draws it without asking again */
    char *layout = NULL;
    if (st == HL_OK && (hl_model_root_c(m)->ncomps || hl_model_root_c(m)->nports)) {
        hl_render_opts ro;
        memset(&ro, 0, sizeof ro);
        ro.all_ports = 1;
        if (s->draw->render_layout_json(m, &ro, &layout, NULL, d) != HL_OK)
            layout = NULL;
    }
    pthread_mutex_unlock(&s->lock);
    double t1 = hl_clock_seconds();
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "path", path);
    cJSON_AddItemToObject(j, "messages", messages_json(d));
    cJSON_AddNumberToObject(j, "load_s", t1 - t0);
    if (st == HL_OK) {
        cJSON_AddItemToObject(j, "model", cJSON_Parse(text));
        if (layout)
            cJSON_AddItemToObject(j, "layout", cJSON_Parse(layout));
    }
    free(layout);
    free(text);
    if (m)
        hl_model_destroy(m);
    hl_diag_destroy(d);
    return send_json(c, st == HL_OK ? 200 : 422, j);
}

static enum MHD_Result answer_check(hl_studio *s, struct MHD_Connection *c, const request *rq)
{
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    pthread_mutex_lock(&s->lock);
    hl_status st = model_from_body(s, rq, "model", d, &m);
    if (st == HL_OK) {
        hl_run_opts ro = hl_job_run_opts(s->job);
        st = hl_model_check_opts(m, &ro);
    }
    pthread_mutex_unlock(&s->lock);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddBoolToObject(j, "ok", st == HL_OK);
    cJSON_AddItemToObject(j, "messages", messages_json(d));
    if (m)
        hl_model_destroy(m);
    hl_diag_destroy(d);
    return send_json(c, 200, j);
}

/* POST /api/layout?system=PATH: the blocks of one system of the page's model as hoplite
 * render lays them out, with every port shown. */
static enum MHD_Result answer_layout(hl_studio *s, struct MHD_Connection *c, const request *rq)
{
    const char *sys = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "system");
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL;
    char *text = NULL;
    pthread_mutex_lock(&s->lock);
    hl_status st = model_from_body(s, rq, "model", d, &m);
    if (st == HL_OK) {
        hl_render_opts ro;
        memset(&ro, 0, sizeof ro);
        ro.system = sys && *sys ? sys : NULL;
        ro.all_ports = 1;
        st = s->draw->render_layout_json(m, &ro, &text, NULL, d);
    }
    pthread_mutex_unlock(&s->lock);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddBoolToObject(j, "ok", st == HL_OK);
    cJSON_AddItemToObject(j, "messages", messages_json(d));
    if (st == HL_OK)
        cJSON_AddItemToObject(j, "layout", cJSON_Parse(text));
    free(text);
    if (m)
        hl_model_destroy(m);
    hl_diag_destroy(d);
    return send_json(c, st == HL_OK ? 200 : 422, j);
}

/* Save: an unchanged model (its document equal to the file's own) leaves the file as it
 * is, byte for byte; otherwise the model is written over the file in place, keeping its
 * comments and layout (hl_netlist_write_over; a new file: the netlist writer), atomically. A save over one
 * of the model's own subsystem files is refused. */
static enum MHD_Result answer_save(hl_studio *s, struct MHD_Connection *c, const request *rq)
{
    const char *arg = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "path");
    char path[PATH_MAX];
    const char *why;
    if (!resolve_path(s, arg, 1, path, sizeof path, &why))
        return send_error(c, 403, "%s: %s", arg ? arg : "(none)", why);
    if (!ends_with(path, ".xml"))
        return send_error(c, 403, "%s: the studio saves .xml netlists only", path);
    hl_diag *d = hl_diag_create();
    hl_model *m = NULL, *old = NULL;
    int unchanged = 0;
    pthread_mutex_lock(&s->lock);
    hl_status st = model_from_body(s, rq, path, d, &m);
    if (st == HL_OK)
        st = check_sources(s, m, path, d);
    for (size_t i = 0; st == HL_OK && i < hl_model_root_c(m)->ncomps; i++) {
        const hl_def_system *sub = hl_model_root_c(m)->comps[i]->sub;
        if (sub && sub->source && hl_same_file(sub->source, path) == 1)
            st = hl_diag_error(d, HL_ERR_IO, hl_where_file(path, 0),
                               "will not write over '%s': subsystem '%s' is read from it",
                               path, sub->name);
    }
    struct stat sb;
    if (st == HL_OK && stat(path, &sb) == 0 && S_ISREG(sb.st_mode)) {
        hl_diag *od = hl_diag_create();
        char *otext = NULL;
        if (hl_netlist_read(hl_job_registry(s->job), path, &s->limits.netlist, od, &old) ==
                HL_OK &&
            hl_model_to_json(old, &otext, NULL, od) == HL_OK) {
            cJSON *a = cJSON_Parse(otext), *b = cJSON_ParseWithLength(rq->body, rq->len);
            unchanged = a && b && cJSON_Compare(a, b, 1);
            cJSON_Delete(a);
            cJSON_Delete(b);
        }
        free(otext);
        if (old)
            hl_model_destroy(old);
        hl_diag_destroy(od);
    }
    int kept = 0;
    if (st == HL_OK && !unchanged)
        st = hl_netlist_write_over(m, path, &s->limits.netlist, d, &kept);
    pthread_mutex_unlock(&s->lock);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddBoolToObject(j, "ok", st == HL_OK);
    cJSON_AddBoolToObject(j, "written", st == HL_OK && !unchanged);
    cJSON_AddBoolToObject(j, "kept", kept);
    cJSON_AddStringToObject(j, "path", path);
    cJSON_AddItemToObject(j, "messages", messages_json(d));
    if (m)
        hl_model_destroy(m);
    hl_diag_destroy(d);
    return send_json(c, st == HL_OK ? 200 : 422, j);
}

/* The model files under the served folder (links and dot folders not followed). */
static void list_dir(int dfd, const char *prefix, int depth, cJSON *out, size_t *count)
{
    DIR *dir = fdopendir(dfd);
    if (!dir) {
        close(dfd);
        return;
    }
    struct dirent *e;
    while ((e = readdir(dir)) && *count < LIST_MAX) {
        if (e->d_name[0] == '.')
            continue;
        struct stat st;
        if (fstatat(dirfd(dir), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0)
            continue;
        char rel[PATH_MAX];
        int k = snprintf(rel, sizeof rel, "%s%s%s", prefix, *prefix ? "/" : "", e->d_name);
        if (k < 0 || (size_t)k >= sizeof rel)
            continue;
        if (S_ISDIR(st.st_mode) && depth < LIST_DEPTH) {
            int sub = openat(dirfd(dir), e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW);
            if (sub >= 0)
                list_dir(sub, rel, depth + 1, out, count);
        } else if (S_ISREG(st.st_mode) && (ends_with(e->d_name, ".xml") ||
                                           hl_hmf_is_hmf_path(e->d_name))) {
            cJSON_AddItemToArray(out, cJSON_CreateString(rel));
            ++*count;
        }
    }
    closedir(dir);
}

static enum MHD_Result answer_files(hl_studio *s, struct MHD_Connection *c)
{
    cJSON *j = cJSON_CreateObject(), *a = cJSON_CreateArray();
    cJSON_AddItemToObject(j, "files", a);
    cJSON_AddStringToObject(j, "root", s->root);
    size_t count = 0;
    int fd = open(".", O_RDONLY | O_DIRECTORY);
    if (fd >= 0)
        list_dir(fd, "", 0, a, &count);
    cJSON_AddBoolToObject(j, "truncated", count >= LIST_MAX);
    return send_json(c, 200, j);
}

/* --------------------------------------------------------------------- runs ---- */

typedef struct run_ctx {
    hl_studio *s;
    run *r;
} run_ctx;

static int progress(void *ctx, const hl_progress *p)
{
    run_ctx *rc = ctx;
    pthread_mutex_lock(&rc->s->runs_lock);
    rc->r->steps_done = p->steps_done;
    rc->r->steps_total = p->steps_total;
    rc->r->time = p->time;
    rc->r->wall = p->wall;
    rc->r->seq++;
    int stop = rc->r->cancel;
    pthread_cond_broadcast(&rc->s->runs_cond);
    pthread_mutex_unlock(&rc->s->runs_lock);
    return stop;
}

static void *run_thread(void *arg)
{
    run_ctx *rc = arg;
    hl_status st = hl_job_run(rc->r->m, progress, rc);
    pthread_mutex_lock(&rc->s->runs_lock);
    rc->r->status = st;
    rc->r->state = RUN_DONE;
    rc->r->seq++;
    pthread_cond_broadcast(&rc->s->runs_cond);
    pthread_mutex_unlock(&rc->s->runs_lock);
    free(rc);
    return NULL;
}

static void run_free(run *r)
{
    if (!r)
        return;
    if (r->has_thread)
        pthread_join(r->thread, NULL);
    if (r->m)
        hl_model_destroy(r->m);
    hl_diag_destroy(r->d);
    free(r);
}

static run *find_run(hl_studio *s, struct MHD_Connection *c)
{
    const char *arg = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "run");
    long id;
    if (!arg || !hl_parse_long(arg, &id) || id <= 0)
        return NULL;
    for (int i = 0; i < KEEP_RUNS; i++)
        if (s->runs[i] && s->runs[i]->id == (unsigned long)id)
            return s->runs[i];
    return NULL;
}

/* A slot for a new run under runs_lock: a free one, else the oldest finished run without
 * an open stream, else an unclaimed one past its time; -1 when the bound of runs at once
 * is reached (then *busy) or every slot holds a live run. */
static int run_slot(hl_studio *s, int *busy)
{
    int active = 0, slot = -1, oldest = -1;
    double now = hl_clock_seconds();
    for (int i = 0; i < KEEP_RUNS; i++) {
        run *r = s->runs[i];
        if (r && r->state == RUN_READY && now - r->created > UNCLAIMED_SECONDS) {
            run_free(r);
            s->runs[i] = r = NULL;
        }
        if (!r) {
            if (slot < 0)
                slot = i;
        } else if (r->state != RUN_DONE) {
            active++;
        } else if (!r->streams && (oldest < 0 || r->id < s->runs[oldest]->id)) {
            oldest = i;
        }
    }
    *busy = active >= s->max_runs;
    if (*busy)
        return -1;
    if (slot < 0 && oldest >= 0) {
        run_free(s->runs[oldest]);
        s->runs[oldest] = NULL;
        slot = oldest;
    }
    return slot;
}

/* POST /api/run: build and initialise the page's model now (its problems are the answer),
 * run it when its event stream opens. */
static enum MHD_Result answer_run(hl_studio *s, struct MHD_Connection *c, const request *rq)
{
    run *r = calloc(1, sizeof *r);
    if (!r || !(r->d = hl_diag_create())) {
        free(r);
        return send_error(c, 500, "out of memory");
    }
    pthread_mutex_lock(&s->lock);
    hl_status st = model_from_body(s, rq, "model", r->d, &r->m);
    if (st == HL_OK)
        st = hl_job_init(s->job, r->m);
    pthread_mutex_unlock(&s->lock);
    if (st != HL_OK) {
        cJSON *j = cJSON_CreateObject();
        cJSON_AddBoolToObject(j, "ok", 0);
        cJSON_AddItemToObject(j, "messages", messages_json(r->d));
        run_free(r);
        return send_json(c, 422, j);
    }
    pthread_mutex_lock(&s->runs_lock);
    int busy = 0, slot = s->sweeping ? -1 : run_slot(s, &busy);
    busy |= s->sweeping;
    if (slot >= 0) {
        r->id = ++s->next_id;
        r->created = hl_clock_seconds();
        r->steps_total = hl_model_steps_total(r->m);
        s->runs[slot] = r;
    }
    pthread_mutex_unlock(&s->runs_lock);
    if (slot < 0) {
        run_free(r);
        return send_error(c, 429, busy ? "%d runs are going on already: wait for one to end"
                                       : "every run slot is in use (%d)",
                          s->max_runs);
    }
    cJSON *j = cJSON_CreateObject();
    cJSON_AddBoolToObject(j, "ok", 1);
    cJSON_AddNumberToObject(j, "run", r->id);
    cJSON_AddNumberToObject(j, "steps", (double)r->steps_total);
    cJSON_AddItemToObject(j, "messages", messages_json(r->d));
    return send_json(c, 200, j);
}

typedef struct stream {
    hl_studio *s;
    run *r;
    unsigned long seen;
    int finished;
} stream;

/* The event stream of a run: "progress" events while it runs, one "done" at the end. The
 * run starts when its stream opens and stops when the stream closes (the page went away). */
static ssize_t stream_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    (void)pos;
    stream *st = cls;
    hl_studio *s = st->s;
    if (st->finished)
        return MHD_CONTENT_READER_END_OF_STREAM;
    pthread_mutex_lock(&s->runs_lock);
    run *r = st->r;
    if (r->state == RUN_READY) {
        run_ctx *rc = malloc(sizeof *rc);
        if (rc) {
            rc->s = s;
            rc->r = r;
            r->state = RUN_RUNNING;
            if (pthread_create(&r->thread, NULL, run_thread, rc) == 0) {
                r->has_thread = 1;
            } else {
                free(rc);
                r->state = RUN_DONE;
                r->status = HL_ERR_NOMEM;
            }
        }
    }
    if (r->state != RUN_DONE && r->seq == st->seen) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 100000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&s->runs_cond, &s->runs_lock, &ts);
    }
    st->seen = r->seq;
    int n;
    if (r->state == RUN_DONE) {
        n = snprintf(buf, max,
                     "event: done\ndata: {\"run\":%u,\"ok\":%s,\"status\":\"%s\","
                     "\"steps_done\":%ld,\"steps_total\":%ld,\"time\":%.17g,\"wall\":%.6g}"
                     "\n\n",
                     r->id, r->status == HL_OK ? "true" : "false", hl_status_name(r->status),
                     r->steps_done, r->steps_total, r->time, r->wall);
        st->finished = 1;
    } else {
        n = snprintf(buf, max,
                     "event: progress\ndata: {\"run\":%u,\"steps_done\":%ld,"
                     "\"steps_total\":%ld,\"time\":%.17g,\"wall\":%.6g}\n\n",
                     r->id, r->steps_done, r->steps_total, r->time, r->wall);
    }
    pthread_mutex_unlock(&s->runs_lock);
    if (n < 0 || (size_t)n >= max)
        return MHD_CONTENT_READER_END_WITH_ERROR;
    return n;
}

static void stream_free(void *cls)
{
    stream *st = cls;
    pthread_mutex_lock(&st->s->runs_lock);
    st->r->streams--;
    if (st->r->state != RUN_DONE)
        st->r->cancel = 1;
    pthread_mutex_unlock(&st->s->runs_lock);
    free(st);
}

static enum MHD_Result answer_events(hl_studio *s, struct MHD_Connection *c)
{
    pthread_mutex_lock(&s->runs_lock);
    run *r = find_run(s, c);
    stream *st = r ? calloc(1, sizeof *st) : NULL;
    if (st) {
        st->s = s;
        st->r = r;
        r->streams++;
    }
    pthread_mutex_unlock(&s->runs_lock);
    if (!r)
        return send_error(c, 404, "no such run");
    if (!st)
        return send_error(c, 500, "out of memory");
    struct MHD_Response *resp =
        MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 1024, stream_read, st, stream_free);
    if (!resp) {
        stream_free(st);
        return MHD_NO;
    }
    MHD_add_response_header(resp, "Content-Type", "text/event-stream");
    secure_headers(resp);
    enum MHD_Result res = MHD_queue_response(c, 200, resp);
    MHD_destroy_response(resp);
    return res;
}

/* GET /api/results?run=ID: what a finished run logged, SI units. */
static enum MHD_Result answer_results(hl_studio *s, struct MHD_Connection *c)
{
    pthread_mutex_lock(&s->runs_lock);
    run *r = find_run(s, c);
    int done = r && r->state == RUN_DONE;
    if (done)
        r->streams++; /* kept while it is written */
    pthread_mutex_unlock(&s->runs_lock);
    if (!r)
        return send_error(c, 404, "no such run");
    if (!done)
        return send_error(c, 409, "run %u has not finished", r->id);
    const hl_model *m = r->m;
    size_t n = hl_results_nsamples(m);
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "run", r->id);
    cJSON_AddBoolToObject(j, "complete", hl_model_complete(m));
    cJSON_AddStringToObject(j, "status", hl_status_name(r->status));
    cJSON_AddNumberToObject(j, "wall_s", hl_model_wall_seconds(m));
    cJSON_AddItemToObject(j, "messages", messages_json(r->d));
    cJSON_AddItemToObject(j, "time", cJSON_CreateDoubleArray(hl_results_time(m), (int)n));
    cJSON *vars = cJSON_CreateArray();
    cJSON_AddItemToObject(j, "vars", vars);
    for (size_t i = 0; i < hl_results_nvars(m); i++) {
        cJSON *v = cJSON_CreateObject();
        cJSON_AddItemToArray(vars, v);
        cJSON_AddStringToObject(v, "name", hl_results_name(m, i));
        cJSON_AddStringToObject(v, "unit", hl_results_unit(m, i));
        cJSON_AddItemToObject(v, "values",
                              cJSON_CreateDoubleArray(hl_results_values(m, i), (int)n));
    }
    pthread_mutex_lock(&s->runs_lock);
    r->streams--;
    pthread_mutex_unlock(&s->runs_lock);
    return send_json(c, 200, j);
}

/* ------------------------------------------------------------------- sweeps ---- */

/* Values a sweep from the page may have. */
#define SWEEP_MAX_VALUES 64

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* POST /api/sweep {"model": DOC, "param": NAME, "values": [V...], "summary": VAR}: a batch
 * plan (docs/batch.md) of the page's model with one run per value, run by the batch engine
 * in a private temporary folder (outside the served folder, removed afterwards); the answer
 * is its summary table: each run's value, state, message and final/min/max of VAR. */
static enum MHD_Result answer_sweep(hl_studio *s, struct MHD_Connection *c, const request *rq)
{
    cJSON *in = cJSON_ParseWithLength(rq->body ? rq->body : "", rq->len);
    const cJSON *doc = cJSON_GetObjectItemCaseSensitive(in, "model");
    const cJSON *param = cJSON_GetObjectItemCaseSensitive(in, "param");
    const cJSON *values = cJSON_GetObjectItemCaseSensitive(in, "values");
    const cJSON *var = cJSON_GetObjectItemCaseSensitive(in, "summary");
    int nvals = cJSON_IsArray(values) ? cJSON_GetArraySize(values) : 0;
    if (!cJSON_IsObject(doc) || !cJSON_IsString(param) || nvals < 1 ||
        nvals > SWEEP_MAX_VALUES || (var && !cJSON_IsString(var))) {
        cJSON_Delete(in);
        return send_error(c, 400, "a sweep needs a model, a parameter and 1 to %d values",
                          SWEEP_MAX_VALUES);
    }
    pthread_mutex_lock(&s->runs_lock);
    int busy = s->sweeping;
    for (int i = 0; i < KEEP_RUNS; i++)
        busy |= s->runs[i] && s->runs[i]->state == RUN_RUNNING;
    if (!busy)
        s->sweeping = 1;
    pthread_mutex_unlock(&s->runs_lock);
    if (busy) {
        cJSON_Delete(in);
        return send_error(c, 429, "a run or a sweep goes on already: wait for it to end");
    }
    hl_diag *d = hl_diag_create();
    char dir[] = "/tmp/hoplite-studio-sweep-XXXXXX";
    const char *tmp = getenv("TMPDIR");
    char tdir[PATH_MAX];
    snprintf(tdir, sizeof tdir, "%s/hoplite-studio-sweep-XXXXXX", tmp && *tmp ? tmp : "/tmp");
    char *made = mkdtemp(tdir);
    if (!made)
        made = mkdtemp(dir);
    char mpath[PATH_MAX + 16], ppath[PATH_MAX + 16], opath[PATH_MAX + 16];
    hl_status st = made ? HL_OK
                        : hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                                        "cannot make a temporary folder: %s", strerror(errno));
    hl_model *m = NULL;
    if (st == HL_OK) {
        snprintf(mpath, sizeof mpath, "%s/model.xml", made);
        snprintf(ppath, sizeof ppath, "%s/sweep.json", made);
        snprintf(opath, sizeof opath, "%s/out", made);
        char *text = cJSON_PrintUnformatted(doc);
        pthread_mutex_lock(&s->lock);
        st = hl_model_from_json(hl_job_registry(s->job), text ? text : "",
                                text ? strlen(text) : 0, "model", &s->limits.netlist, d, &m);
        if (st == HL_OK)
            st = check_sources(s, m, NULL, d);
        if (st == HL_OK)
            st = hl_netlist_write(m, mpath, d);
        pthread_mutex_unlock(&s->lock);
        free(text);
    }
    if (st == HL_OK) {
        cJSON *plan = cJSON_CreateObject(), *sweeps = cJSON_CreateArray(),
              *sw = cJSON_CreateObject(), *grid = cJSON_CreateObject(),
              *metrics = cJSON_CreateArray();
        cJSON_AddStringToObject(plan, "description", "hoplite studio: a sweep from the page");
        cJSON_AddStringToObject(plan, "model", "model.xml");
        cJSON_AddItemToObject(plan, "sweeps", sweeps);
        cJSON_AddItemToArray(sweeps, sw);
        cJSON_AddStringToObject(sw, "name", "sweep");
        cJSON_AddItemToObject(sw, "grid", grid);
        cJSON_AddItemToObject(grid, param->valuestring, cJSON_Duplicate(values, 1));
        static const char *const stats[] = {"final", "min", "max"};
        if (var && *var->valuestring) {
            cJSON_AddItemToObject(plan, "metrics", metrics);
            for (int i = 0; i < 3; i++) {
                cJSON *e = cJSON_CreateObject();
                cJSON_AddStringToObject(e, "name", stats[i]);
                cJSON_AddStringToObject(e, "var", var->valuestring);
                cJSON_AddStringToObject(e, "stat", stats[i]);
                cJSON_AddItemToArray(metrics, e);
            }
        } else {
            cJSON_Delete(metrics);
        }
        char *ptext = cJSON_Print(plan);
        cJSON_Delete(plan);
        st = ptext ? hl_out_write_all(ppath, "sweep plan", ptext, strlen(ptext), d)
                   : HL_ERR_NOMEM;
        free(ptext);
    }
    hl_batch *b = NULL;
    cJSON *out = cJSON_CreateObject();
    if (st == HL_OK) {
        hl_batch_opts bo;
        memset(&bo, 0, sizeof bo);
        bo.plan = ppath;
        bo.out_dir = opath;
        bo.jobs = s->max_runs;
        bo.limits = s->limits;
        bo.plugins = s->plugins;
        bo.nplugins = s->nplugins;
        /* without the model lock: the batch forks (its plan check, its workers), and each
         * fork takes the lock itself (the fork gate, above), so other requests go on */
        st = hl_batch_open(&bo, &b, d);
        hl_status ex = st == HL_OK ? hl_batch_execute(b, d) : st;
        if (st == HL_OK) {
            const hl_plan *pl = hl_batch_plan(b);
            cJSON *runs = cJSON_CreateArray();
            cJSON_AddItemToObject(out, "runs", runs);
            for (size_t i = 0; i < pl->nruns; i++) {
                const hl_run_outcome *oc = hl_batch_outcome(b, i);
                cJSON *e = cJSON_CreateObject();
                cJSON_AddItemToArray(runs, e);
                cJSON_AddStringToObject(e, "name", pl->runs[i].name);
                cJSON_AddStringToObject(e, "value", pl->runs[i].nsets
                                                        ? pl->runs[i].sets[0].value : "");
                cJSON_AddStringToObject(e, "state", oc->state == HL_RUN_OK ? "ok" : "failed");
                if (oc->message)
                    cJSON_AddStringToObject(e, "message", oc->message);
                cJSON_AddNumberToObject(e, "wall_s", oc->wall_s);
                for (size_t k = 0; k < pl->nmetrics && oc->metrics; k++)
                    if (isfinite(oc->metrics[k]))
                        cJSON_AddNumberToObject(e, pl->metrics[k].name, oc->metrics[k]);
            }
            cJSON_AddBoolToObject(out, "ok", ex == HL_OK);
        }
    }
    hl_batch_close(b);
    if (m)
        hl_model_destroy(m);
    if (made)
        nftw(made, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
    pthread_mutex_lock(&s->runs_lock);
    s->sweeping = 0;
    pthread_mutex_unlock(&s->runs_lock);
    cJSON_AddItemToObject(out, "messages", messages_json(d));
    hl_diag_destroy(d);
    cJSON_Delete(in);
    return send_json(c, st == HL_OK ? 200 : 422, out);
}

/* --------------------------------------------------------------- dispatch ---- */

static enum MHD_Result answer_static(struct MHD_Connection *c, const char *url)
{
    const hl_studio_asset *a = hl_studio_asset_find(strcmp(url, "/") == 0 ? "/index.html" : url);
    if (!a)
        return send_error(c, 404, "%s: not found", url);
    return send_buf(c, 200, a->mime, (char *)a->data, a->len, MHD_RESPMEM_PERSISTENT);
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *c, const char *url,
                              const char *method, const char *version, const char *upload,
                              size_t *upload_size, void **con_cls)
{
    (void)version;
    hl_studio *s = cls;
    request *rq = *con_cls;
    int post = strcmp(method, "POST") == 0;
    if (!rq) {
        rq = calloc(1, sizeof *rq);
        if (!rq)
            return MHD_NO;
        *con_cls = rq;
        int page = strcmp(url, "/") == 0 || strcmp(url, "/index.html") == 0;
        if (!post && strcmp(method, "GET") != 0) {
            rq->refused = 1;
            return send_error(c, 405, "%s: method not allowed", method);
        }
        if (!host_ok(s, c)) {
            rq->refused = 1;
            return send_error(c, 403, "wrong Host: the studio answers %s only", s->host_ip);
        }
        if (!origin_ok(s, c)) {
            rq->refused = 1;
            return send_error(c, 403, "cross-site request refused (Origin is not the studio)");
        }
        if (!token_ok(s, c, page)) {
            rq->refused = 1;
            return send_error(c, 403, "missing or wrong token: open the URL hoplite studio "
                                      "printed");
        }
        const char *cl = MHD_lookup_connection_value(c, MHD_HEADER_KIND, "Content-Length");
        long n = 0;
        if (cl && (!hl_parse_long(cl, &n) || n < 0 || (unsigned long)n > s->max_body)) {
            rq->refused = 1;
            return send_error(c, 413, "request body over %zu bytes", s->max_body);
        }
        if (post)
            return MHD_YES; /* the body comes in the next calls */
    }
    if (rq->refused)
        return MHD_YES;
    if (post && *upload_size) {
        size_t k = *upload_size;
        *upload_size = 0;
        if (rq->too_big || rq->len + k > s->max_body) {
            rq->too_big = 1;
            return MHD_YES;
        }
        if (rq->len + k + 1 > rq->cap) {
            size_t cap = rq->cap ? rq->cap : 4096;
            while (cap < rq->len + k + 1)
                cap *= 2;
            char *nb = realloc(rq->body, cap);
            if (!nb)
                return MHD_NO;
            rq->body = nb;
            rq->cap = cap;
        }
        memcpy(rq->body + rq->len, upload, k);
        rq->len += k;
        rq->body[rq->len] = '\0';
        return MHD_YES;
    }
    if (rq->too_big)
        return send_error(c, 413, "request body over %zu bytes", s->max_body);
    if (!post) {
        if (strcmp(url, "/api/registry") == 0)
            return send_buf(c, 200, "application/json", s->registry_json,
                            strlen(s->registry_json), MHD_RESPMEM_PERSISTENT);
        if (strcmp(url, "/api/symbols") == 0)
            return send_buf(c, 200, "application/json", s->symbols_json,
                            strlen(s->symbols_json), MHD_RESPMEM_PERSISTENT);
        if (strcmp(url, "/api/files") == 0)
            return answer_files(s, c);
        if (strcmp(url, "/api/open") == 0)
            return answer_open(s, c);
        if (strcmp(url, "/api/events") == 0)
            return answer_events(s, c);
        if (strcmp(url, "/api/results") == 0)
            return answer_results(s, c);
        if (strncmp(url, "/api/", 5) == 0)
            return send_error(c, 404, "%s: no such call", url);
        if (strcmp(url, "/index.html") == 0 || strcmp(url, "/") == 0) {
            /* the page: the token of the URL becomes a cookie the page's requests carry */
            const hl_studio_asset *a = hl_studio_asset_find("/index.html");
            struct MHD_Response *r = MHD_create_response_from_buffer(
                a->len, (void *)a->data, MHD_RESPMEM_PERSISTENT);
            if (!r)
                return MHD_NO;
            char cookie[96];
            snprintf(cookie, sizeof cookie,
                     "hoplite_token=%s; Path=/; HttpOnly; SameSite=Strict", s->token);
            MHD_add_response_header(r, "Set-Cookie", cookie);
            MHD_add_response_header(r, "Content-Type", a->mime);
            secure_headers(r);
            enum MHD_Result res = MHD_queue_response(c, 200, r);
            MHD_destroy_response(r);
            return res;
        }
        return answer_static(c, url);
    }
    if (strcmp(url, "/api/check") == 0)
        return answer_check(s, c, rq);
    if (strcmp(url, "/api/save") == 0)
        return answer_save(s, c, rq);
    if (strcmp(url, "/api/layout") == 0)
        return answer_layout(s, c, rq);
    if (strcmp(url, "/api/sweep") == 0)
        return answer_sweep(s, c, rq);
    if (strcmp(url, "/api/run") == 0)
        return answer_run(s, c, rq);
    return send_error(c, 404, "%s: no such call", url);
}

static void completed(void *cls, struct MHD_Connection *c, void **con_cls,
                      enum MHD_RequestTerminationCode why)
{
    (void)cls;
    (void)c;
    (void)why;
    request *rq = *con_cls;
    if (rq) {
        free(rq->body);
        free(rq);
        *con_cls = NULL;
    }
}

/* ----------------------------------------------------------------- life ---- */

hl_status hl_studio_start(const hl_studio_opts *o, hl_diag *d, hl_studio **out)
{
    *out = NULL;
    hl_studio *s = calloc(1, sizeof *s);
    if (!s)
        return hl_diag_error(d, HL_ERR_NOMEM, hl_where_none(), "out of memory");
    const char *folder = o->folder ? o->folder : ".";
    if (!realpath(folder, s->root) || chdir(s->root) != 0) {
        hl_status st = hl_diag_error(d, HL_ERR_IO, hl_where_file(folder, 0),
                                     "cannot serve this folder: %s", strerror(errno));
        free(s);
        return st;
    }
    s->rootlen = strlen(s->root);
    s->max_body = o->max_body ? o->max_body : HL_STUDIO_MAX_BODY;
    s->max_runs = o->max_runs > 0 ? o->max_runs : HL_STUDIO_MAX_RUNS;
    s->limits = o->limits;
    unsigned char rnd[16];
    if (getrandom(rnd, sizeof rnd, 0) != (ssize_t)sizeof rnd) {
        free(s);
        return hl_diag_error(d, HL_ERR_IO, hl_where_none(), "getrandom: %s", strerror(errno));
    }
    for (size_t i = 0; i < sizeof rnd; i++)
        snprintf(s->token + 2 * i, 3, "%02x", rnd[i]);
    hl_job_opts jo = hl_job_opts_default();
    jo.limits = o->limits;
    jo.plugins = o->plugins;
    jo.nplugins = o->nplugins;
    hl_status st = hl_job_create(&jo, d, &s->job);
    if (st == HL_OK)
        st = hl_registry_to_json(hl_job_registry(s->job), &s->registry_json, NULL, d);
    s->draw = o->draw;
    s->plugins = o->plugins; /* the command line's: they live as long as the studio */
    s->nplugins = o->nplugins;
    if (st == HL_OK)
        st = s->draw->render_symbols_json(hl_job_registry(s->job), &s->symbols_json, NULL, d);
    if (st != HL_OK) {
        free(s->registry_json);
        free(s->symbols_json);
        hl_job_destroy(s->job);
        free(s);
        return st;
    }
    pthread_mutex_init(&s->lock, NULL);
    pthread_mutex_init(&s->runs_lock, NULL);
    pthread_cond_init(&s->runs_cond, NULL);
    pthread_once(&fork_gate_once, gate_install);
    fork_gate = &s->lock;
    struct sockaddr_in addr;
    memset(&addr, 0, sizeof addr);
    addr.sin_family = AF_INET;
    addr.sin_port = htons((uint16_t)o->port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    s->mhd = MHD_start_daemon(MHD_USE_THREAD_PER_CONNECTION | MHD_USE_INTERNAL_POLLING_THREAD,
                              0, NULL, NULL, handle, s, MHD_OPTION_SOCK_ADDR, &addr,
                              MHD_OPTION_NOTIFY_COMPLETED, completed, s,
                              MHD_OPTION_CONNECTION_LIMIT, 64u,
                              MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)64 << 10,
                              MHD_OPTION_CONNECTION_TIMEOUT, 120u, MHD_OPTION_END);
    if (!s->mhd) {
        st = hl_diag_error(d, HL_ERR_IO, hl_where_none(),
                           "cannot listen on 127.0.0.1:%u (is the port taken?)", o->port);
        hl_studio_stop(s);
        return st;
    }
    const union MHD_DaemonInfo *info = MHD_get_daemon_info(s->mhd, MHD_DAEMON_INFO_BIND_PORT);
    s->port = info ? info->port : o->port;
    snprintf(s->host_ip, sizeof s->host_ip, "127.0.0.1:%u", s->port);
    snprintf(s->host_name, sizeof s->host_name, "localhost:%u", s->port);
    snprintf(s->origin_ip, sizeof s->origin_ip, "http://127.0.0.1:%u", s->port);
    snprintf(s->origin_name, sizeof s->origin_name, "http://localhost:%u", s->port);
    int k = snprintf(s->url, sizeof s->url, "http://127.0.0.1:%u/?token=%s", s->port, s->token);
    if (o->open && k > 0 && (size_t)k < sizeof s->url) {
        size_t at = (size_t)k;
        static const char hex[] = "0123456789ABCDEF";
        at += (size_t)snprintf(s->url + at, sizeof s->url - at, "&open=");
        for (const unsigned char *p = (const unsigned char *)o->open;
             *p && at + 4 < sizeof s->url; p++) {
            if ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                (*p >= '0' && *p <= '9') || strchr("-_./~", *p)) {
                s->url[at++] = (char)*p;
            } else {
                s->url[at++] = '%';
                s->url[at++] = hex[*p >> 4];
                s->url[at++] = hex[*p & 15];
            }
        }
        s->url[at] = '\0';
    }
    *out = s;
    return HL_OK;
}

const char *hl_studio_url(const hl_studio *s)
{
    return s->url;
}

void hl_studio_stop(hl_studio *s)
{
    if (!s)
        return;
    pthread_mutex_lock(&s->runs_lock);
    for (int i = 0; i < KEEP_RUNS; i++)
        if (s->runs[i])
            s->runs[i]->cancel = 1;
    pthread_mutex_unlock(&s->runs_lock);
    if (s->mhd)
        MHD_stop_daemon(s->mhd);
    for (int i = 0; i < KEEP_RUNS; i++)
        run_free(s->runs[i]);
    if (fork_gate == &s->lock)
        fork_gate = NULL;
    pthread_cond_destroy(&s->runs_cond);
    pthread_mutex_destroy(&s->runs_lock);
    pthread_mutex_destroy(&s->lock);
    free(s->registry_json);
    free(s->symbols_json);
    hl_job_destroy(s->job);
    free(s);
}

const hl_studio_api *hl_studio_api_get(int version)
{
    static const hl_studio_api api = {hl_studio_start, hl_studio_url, hl_studio_stop};
    return version == HL_STUDIO_API_VERSION ? &api : NULL;
}
