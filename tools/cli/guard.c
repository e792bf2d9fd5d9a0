/* hoplite CLI — a plug-in that crashes or exits is reported, not silent
 * (docs/robustness.md, "Plug-ins that crash").
 *
 * A plug-in is native code in the process: a fault in it (SIGSEGV, SIGBUS, SIGILL, SIGFPE,
 * an abort()) would end hoplite with the signal and no word, and an exit() in it would end
 * hoplite with the plug-in's code, 0 meaning success with no results. The kernel notes on
 * each thread which plug-in component it is running (hl_plugin_running, plugin.h); here:
 *   - a handler of the fatal signals writes one fixed line naming the signal, the plug-in,
 *     the component and what it was doing ("step"), with write(2) only (the process state
 *     is unknown: no stdio, no malloc), and ends the process with exit code 1 (the run
 *     failed); a fault outside plug-in code is hoplite's own: the handler says so and
 *     re-raises it with the default action (a core dump where they are enabled);
 *   - an atexit() function sees an exit() called inside a plug-in and turns it into a
 *     failure (exit code 1) with the same kind of line.
 * The handler runs on its own stack, so that a stack overflow in a plug-in is reported too.
 */
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hoplite/plugin.h>

#include "cli.h"

static void put(const char *s)
{
    if (!s)
        return;
    size_t n = strlen(s);
    while (n > 0) {
        ssize_t w = write(STDERR_FILENO, s, n);
        if (w <= 0)
            return;
        s += w;
        n -= (size_t)w;
    }
}

static const char *sig_name(int sig)
{
    switch (sig) {
    case SIGSEGV:
        return "SIGSEGV (invalid memory access)";
    case SIGBUS:
        return "SIGBUS (bus error)";
    case SIGILL:
        return "SIGILL (illegal instruction)";
    case SIGFPE:
        return "SIGFPE (arithmetic exception)";
    case SIGABRT:
        return "SIGABRT (abort)";
    default:
        return "a fatal signal";
    }
}

/* "plug-in 'P', component 'C', in its step" (C absent while loading). */
static void put_where(const char *phase, const char *comp, const char *plugin)
{
    put("plug-in '");
    put(plugin ? plugin : "?");
    put("'");
    if (comp) {
        put(", component '");
        put(comp);
        put("'");
    }
    put(strcmp(phase, "load") == 0 ? ", while loading it" : ", in its ");
    if (strcmp(phase, "load") != 0)
        put(phase);
}

static void on_fatal(int sig)
{
    const char *comp = NULL, *plugin = NULL;
    const char *phase = hl_plugin_running(&comp, &plugin);
    if (phase) {
        put("hoplite: error: ");
        put(sig_name(sig));
        put(" in ");
        put_where(phase, comp, plugin);
        put(": the plug-in crashed; the run failed and wrote no results\n");
        _exit(HL_EXIT_FAILED);
    }
    put("hoplite: ");
    put(sig_name(sig));
    put(": an internal error of hoplite (please report it with the model)\n");
    signal(sig, SIG_DFL);
    raise(sig);
}

static void on_exit_call(void)
{
    const char *comp = NULL, *plugin = NULL;
    const char *phase = hl_plugin_running(&comp, &plugin);
    if (!phase)
        return;
    put("hoplite: error: exit() called in ");
    put_where(phase, comp, plugin);
    put(": a plug-in must not end the process; the run failed and wrote no results\n");
    _exit(HL_EXIT_FAILED);
}

void hl_cli_guard_install(void)
{
    /* the handler's own stack: a stack overflow leaves none to run it on */
    static char alt[1 << 16];
    stack_t ss;
    memset(&ss, 0, sizeof ss);
    ss.ss_sp = alt;
    ss.ss_size = sizeof alt;
    int onstack = sigaltstack(&ss, NULL) == 0;
    static const int sigs[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND | (onstack ? SA_ONSTACK : 0);
        sigaction(sigs[i], &sa, NULL);
    }
    atexit(on_exit_call);
}
