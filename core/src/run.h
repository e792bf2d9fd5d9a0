/* hoplite — running a built model (run.c): the step loop of hl_model_step, hl_model_run
 * and hl_model_finish (hoplite/model.h), and the start of a run. Private to core/src. */
#ifndef HOPLITE_RUN_H
#define HOPLITE_RUN_H

#include "model.h"

/* Reset the run state of a model hl_compile built, check its start values are finite and
 * log the sample of step 0 if there is one. On failure the run is marked failed. */
hl_status hl_run_start(hl_model *m);

#endif
