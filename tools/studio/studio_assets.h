/* hoplite studio — the page's files, built into the program (embed_assets.py). */
#ifndef HOPLITE_TOOLS_STUDIO_ASSETS_H
#define HOPLITE_TOOLS_STUDIO_ASSETS_H

#include <stddef.h>

typedef struct hl_studio_asset {
    const char *path; /* "/app.js" */
    const char *mime;
    const unsigned char *data;
    size_t len;
} hl_studio_asset;

/* The file served at path, or NULL. */
const hl_studio_asset *hl_studio_asset_find(const char *path);

#endif
