# Build the rated-orifice plug-in against an installed hoplite, found with pkg-config:
#     make                      (PKG_CONFIG_PATH=<prefix>/lib/x86_64-linux-gnu/pkgconfig make
#                                for a hoplite installed under <prefix>)
#     hoplite run demo.xml --allow-plugins
# The plug-in links libhoplite (pkg-config --libs hoplite), where the kernel functions its
# components call are. Everything but the entry point is hidden.
PKG_CONFIG ?= pkg-config
HOPLITE_CFLAGS := $(shell $(PKG_CONFIG) --cflags hoplite)
HOPLITE_LIBS := $(shell $(PKG_CONFIG) --libs hoplite)
ifneq ($(MAKECMDGOALS),clean)
ifeq ($(shell $(PKG_CONFIG) --exists hoplite && echo yes),)
$(error pkg-config cannot find hoplite: install it (meson install) and set PKG_CONFIG_PATH)
endif
endif

CC ?= cc
CFLAGS ?= -O2 -g
WARN := -std=c17 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wmissing-prototypes \
        -Wstrict-prototypes
PLUGIN := librated_orifice.so

all: $(PLUGIN)

$(PLUGIN): rated_orifice.c
	$(CC) $(WARN) $(CFLAGS) $(HOPLITE_CFLAGS) -fPIC -fvisibility=hidden -shared \
	    -o $@ $< $(LDFLAGS) $(HOPLITE_LIBS)

clean:
	rm -f $(PLUGIN)

.PHONY: all clean
