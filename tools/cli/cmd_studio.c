/* hoplite studio — draw, run and plot circuits in the browser (tools/studio/, docs/studio.md).
 *
 * Serves FOLDER (or FILE's folder, opening FILE) on 127.0.0.1 and prints the URL with its
 * token; runs until SIGINT or SIGTERM. Plug-ins come only from --plugin.
 */
#include <limits.h>
#include <pthread.h>
#include <signal.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../studio/studio.h"
#include "cli.h"

typedef struct studio_args {
    hl_cli_list pos; /* FILE or FOLDER */
    long port;
} studio_args;

#define F(x) offsetof(studio_args, x)
static const hl_cli_opt studio_opts[] = {
    {"--port", NULL, HL_OPT_LONG, "N", "listen on 127.0.0.1 port N (default 0: any free port)",
     F(port), HL_NOFIELD, 0, 65535, 0, NULL, NULL, NULL, NULL},
    {NULL, NULL, HL_OPT_FLAG, NULL, NULL, 0, 0, 0, 0, 0, NULL, NULL, NULL, NULL},
};
#undef F


static const void *call_studio(void *sym, int version)
{
    hl_studio_api_fn get = NULL;
    _Static_assert(sizeof get == sizeof sym, "function and object pointers differ in size");
    memcpy(&get, &sym, sizeof get); /* as hl_cli_draw: dlsym's bits as a function pointer */
    return get(version);
}

/* The studio library (studio.h), loaded as the drawing library is. */
static const hl_studio_api *studio_api(hl_diag *d)
{
    return hl_cli_load_api("HOPLITE_STUDIO_LIBRARY", HL_STUDIO_LIBRARY, "libhoplite-studio",
                           "studio", HL_STUDIO_API_SYMBOL, HL_STUDIO_API_VERSION, call_studio,
                           d);
}

static int studio(const hl_cli *cli, void *vargs)
{
    const studio_args *a = vargs;
    const char *arg = a->pos.n ? a->pos.v[0] : ".";
    struct stat st;
    if (stat(arg, &st) != 0) {
        fprintf(stderr, "hoplite studio: %s: no such file or folder\n", arg);
        return HL_EXIT_INPUT;
    }
    char folder[PATH_MAX];
    const char *open = NULL;
    if (S_ISDIR(st.st_mode)) {
        snprintf(folder, sizeof folder, "%s", arg);
    } else {
        /* a file: serve its folder and open it */
        snprintf(folder, sizeof folder, "%s", arg);
        char *slash = strrchr(folder, '/');
        if (slash) {
            *slash = '\0';
            open = arg + (slash - folder) + 1;
            if (!*folder)
                snprintf(folder, sizeof folder, "/");
        } else {
            snprintf(folder, sizeof folder, ".");
            open = arg;
        }
    }
    hl_diag *d = hl_diag_create();
    if (!d) {
        fputs("hoplite studio: out of memory\n", stderr);
        return HL_EXIT_FAILED;
    }
    const hl_draw_api *draw = hl_cli_draw(cli, d);
    if (!draw) {
        hl_cli_print_diag(d, stderr);
        hl_diag_destroy(d);
        return HL_EXIT_FAILED;
    }
    /* SIGINT and SIGTERM are taken by sigwait below; the server's threads inherit the mask */
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    signal(SIGPIPE, SIG_IGN);
    hl_studio_opts o;
    memset(&o, 0, sizeof o);
    o.folder = folder;
    o.open = open;
    o.port = (unsigned)a->port;
    o.plugins = cli->plugins;
    o.nplugins = cli->nplugins;
    o.limits = cli->limits;
    o.draw = draw;
    const hl_studio_api *api = studio_api(d);
    hl_studio *s = NULL;
    hl_status rc = api ? api->start(&o, d, &s) : HL_ERR_IO;
    hl_cli_print_diag(d, stderr);
    hl_diag_destroy(d);
    if (rc != HL_OK)
        return hl_cli_exit_code(rc);
    printf("hoplite studio: serving %s\n%s\n", folder, api->url(s));
    fputs("(open the URL in a browser on this machine; Ctrl-C stops the studio)\n", stdout);
    fflush(stdout);
    int sig = 0;
    sigwait(&set, &sig);
    api->stop(s);
    return HL_EXIT_OK;
}

const hl_cli_cmd hl_cmd_studio = {
    "studio",
    "[FILE|FOLDER] [options]",
    "draw, run and plot circuits in the browser",
    "Serve FOLDER (default: the current one), or FILE's folder opening FILE, to a\n"
    "page in the browser: edit circuits with ISO 1219 symbols, check, run with live\n"
    "progress and plot the results. The server listens on 127.0.0.1 only and prints\n"
    "a URL holding a random token; only files under the folder are read or written.\n"
    "Plug-ins are loaded only from --plugin, never by the page or a model's <plugin>.",
    studio_opts,
    0,
    1,
    offsetof(studio_args, pos),
    NULL,
    "Stop it with Ctrl-C (SIGINT) or SIGTERM. docs/studio.md tells more.",
    sizeof(studio_args),
    NULL,
    studio,
};
