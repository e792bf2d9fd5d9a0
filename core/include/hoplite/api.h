/* hoplite — HL_API, the mark of the public API.
 *
 * libhoplite (and libhoplite-draw) are compiled with -fvisibility=hidden: a function or
 * variable is exported from the shared library only when its declaration in a public
 * header carries HL_API, so the library's symbol table is exactly its documented API and
 * everything else binds directly inside it (no PLT or GOT indirection on the step path).
 * For code that includes the headers (plug-ins, embedders) HL_API only says that the symbol
 * comes with default visibility from elsewhere, which is what an undefined symbol is anyway.
 */
#ifndef HOPLITE_API_H
#define HOPLITE_API_H

#if defined(__GNUC__)
#define HL_API __attribute__((visibility("default")))
#else
#define HL_API
#endif

#endif
