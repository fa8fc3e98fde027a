/* The EGL surfaceless back end, where this machine has one (else skipped, exit 77). */
#include "gfx.h"
#include "harness.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(void)
{
	char err[1024];
	struct mg_gfx_config cfg = {MG_BACKEND_EGL, 64, 32, 4, NULL};
	struct mg_gfx *g = mg_gfx_create(&cfg, err, sizeof err);
	if (!g) {
		return mg_skip_all("no EGL context here: %s", err);
	}
	const char *v = mg_gfx_version(g);
	int major = 0, minor = 0;
	mg_check(sscanf(v, "%d.%d", &major, &minor) == 2 && major * 10 + minor >= 33,
	         "EGL: GL_VERSION is 3.3 or newer: %s (%s)", v, mg_gfx_renderer(g));
	unsigned char *px = malloc(64 * 32 * 3);
	const float green[3] = {0, 1, 0};
	mg_gfx_begin(g, green);
	/* read first: the arguments of mg_check are evaluated in no set order */
	bool read = mg_gfx_read(g, px, err, sizeof err);
	if (!read)
		memset(px, 0, 3);
	mg_check(read && px[0] == 0 && px[1] == 255 && px[2] == 0,
	         "EGL: a green clear reads back green (%d,%d,%d)%s%s", px[0], px[1], px[2],
	         read ? "" : ": ", read ? "" : err);
	free(px);
	mg_gfx_destroy(g);
	return mg_check_done();
}
