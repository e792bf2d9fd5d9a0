# Build the embedding example against an installed hoplite, found with pkg-config:
#     make            (PKG_CONFIG_PATH=<prefix>/lib/x86_64-linux-gnu/pkgconfig make for a
#                      hoplite installed under <prefix>)
#     ./embed ../step-response/model.xml
# The program links libhoplite; the run path points at the library's folder, so it runs
# without LD_LIBRARY_PATH from any install prefix.
PKG_CONFIG ?= pkg-config
ifneq ($(MAKECMDGOALS),clean)
ifeq ($(shell $(PKG_CONFIG) --exists hoplite && echo yes),)
$(error pkg-config cannot find hoplite: install it (meson install) and set PKG_CONFIG_PATH)
endif
endif
HOPLITE_CFLAGS := $(shell $(PKG_CONFIG) --cflags hoplite)
HOPLITE_LIBS := $(shell $(PKG_CONFIG) --libs hoplite)
# (--variable gives the path without the sysroot that --libs adds: add it here too)
HOPLITE_LIBDIR := $(PKG_CONFIG_SYSROOT_DIR)$(shell $(PKG_CONFIG) --variable=libdir hoplite)

CC ?= cc
CFLAGS ?= -O2 -g
WARN := -std=c17 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wmissing-prototypes \
        -Wstrict-prototypes

embed: embed.c
	$(CC) $(WARN) $(CFLAGS) $(HOPLITE_CFLAGS) -o $@ $< $(LDFLAGS) $(HOPLITE_LIBS) -lm \
	    -Wl,-rpath,$(HOPLITE_LIBDIR)

clean:
	rm -f embed

.PHONY: clean
