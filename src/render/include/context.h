/*
 * An offscreen OpenGL 3.3 core context, behind a small interface so that
 * the back end can change: OSMesa (gone from the newest Mesa releases) or
 * EGL on Mesa's surfaceless platform.  Either way the renderer draws into
 * its own framebuffer objects; the context only has to exist and be current.
 */
#ifndef MG_RENDER_CONTEXT_H
#define MG_RENDER_CONTEXT_H

#include "gl.h"

#include <stdbool.h>
#include <stddef.h>

enum mg_backend { MG_BACKEND_OSMESA, MG_BACKEND_EGL };

/** The back end used when none is asked for: OSMesa if this build has it, else EGL. */
enum mg_backend mg_backend_default(void);
/** "osmesa" or "egl", static storage. */
const char *mg_backend_name(enum mg_backend backend);
/** Parses "osmesa" / "egl"; false for anything else. */
bool mg_backend_parse(const char *name, enum mg_backend *out);

struct mg_context;

/* What a back end provides (context_osmesa.c, context_egl.c). */
struct mg_context_ops {
	const char *name;
	/* Creates a current 3.3 core context; NULL with a message on failure. */
	void *(*create)(char *err, size_t errlen);
	mg_gl_proc (*getproc)(void *impl, const char *name);
	void (*destroy)(void *impl);
};

extern const struct mg_context_ops mg_context_osmesa;
extern const struct mg_context_ops mg_context_egl;

/**
 * Creates an OpenGL 3.3 core context with the back end and makes it
 * current on the calling thread.  NULL with a message in err if the back
 * end is missing or cannot give such a context.
 */
struct mg_context *mg_context_create(enum mg_backend backend, char *err, size_t errlen);
/** Releases the context; NULL does nothing. */
void mg_context_destroy(struct mg_context *ctx);
/** A GL function of the context by full name, NULL if absent; usable as mg_gl_getproc_fn. */
mg_gl_proc mg_context_getproc(const char *name, void *ctx);

#endif
