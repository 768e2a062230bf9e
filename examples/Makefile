# The examples, built as a user builds a program of their own: against an
# installed cylstab found by pkg-config (make install; PKG_CONFIG_PATH at
# its lib/pkgconfig if the prefix is not one pkg-config searches, or for a
# staged install: DESTDIR's .pc files find their tree from where they lie).
#   make            ./brusselator and the plugins ./brusselator_plugin.so,
#                   ./bautin_plugin.so (models for `cylstab ... --model`;
#                   they need only the headers: pkg-config --cflags)
#   make OUT=DIR    the same in DIR
PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -g
OUT ?= .
CYLSTAB_CFLAGS := $(shell $(PKG_CONFIG) --cflags cylstab)
CYLSTAB_LIBS := $(shell $(PKG_CONFIG) --libs cylstab)

PLUGINS := $(OUT)/brusselator_plugin.so $(OUT)/bautin_plugin.so

all: $(OUT)/brusselator $(PLUGINS)

$(OUT)/brusselator: brusselator.c
	@mkdir -p $(OUT)
	$(CC) -std=c11 -Wall -Wextra -Wpedantic $(CFLAGS) $(CYLSTAB_CFLAGS) $< \
	  -o $@ $(LDFLAGS) $(CYLSTAB_LIBS) -lm

$(OUT)/%_plugin.so: %_plugin.c
	@mkdir -p $(OUT)
	$(CC) -std=c11 -Wall -Wextra -Wpedantic -shared -fPIC $(CFLAGS) \
	  $(CYLSTAB_CFLAGS) $< -o $@ $(LDFLAGS)

clean:
	rm -f $(OUT)/brusselator $(PLUGINS)

.PHONY: all clean
