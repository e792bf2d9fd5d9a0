/* A plug-in whose type takes the name of a built-in one (signal.gain). */
#include "table.h"

static const hl_type dup_type = COPY_TYPE("signal.gain", "a second signal.gain", copy_step);

ONE_TYPE_PLUGIN("duplicate", dup_type)
