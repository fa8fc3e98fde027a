/*
 * The figure's PNG, written with libpng instead of cairo's own writer: it
 * records the resolution (pHYs), so that a report sizes the figure as it was
 * drawn, and it compresses at zlib level 3 (about half the time of the
 * default for files a tenth larger; figures are written far more often than
 * they are stored).
 */
#include "figure_impl.h"

#include <math.h>
#include <png.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct png_out {
	png_structp png;
	png_infop info;
	unsigned char *row;
};

static bool rows_out(struct png_out *o, cairo_surface_t *sf, double dpi, FILE *f)
{
	if (setjmp(png_jmpbuf(o->png)))
		return false;
	int w = cairo_image_surface_get_width(sf), h = cairo_image_surface_get_height(sf);
	int stride = cairo_image_surface_get_stride(sf);
	const unsigned char *data = cairo_image_surface_get_data(sf);
	png_init_io(o->png, f);
	png_set_compression_level(o->png, 3);
	png_set_IHDR(o->png, o->info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
	             PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	png_uint_32 ppm = (png_uint_32)lround(dpi / 0.0254);
	png_set_pHYs(o->png, o->info, ppm, ppm, PNG_RESOLUTION_METER);
	png_write_info(o->png, o->info);
	for (int y = 0; y < h; y++) {
		const uint32_t *src = (const uint32_t *)(const void *)(data + (size_t)y * stride);
		for (int x = 0; x < w; x++) { /* RGB24: 0x00RRGGBB in a native word */
			o->row[3 * x] = (unsigned char)(src[x] >> 16);
			o->row[3 * x + 1] = (unsigned char)(src[x] >> 8);
			o->row[3 * x + 2] = (unsigned char)src[x];
		}
		png_write_row(o->png, o->row);
	}
	png_write_end(o->png, o->info);
	return true;
}

bool png_write_surface(cairo_surface_t *sf, double dpi, FILE *f, char *err, size_t errlen)
{
	cairo_surface_flush(sf);
	struct png_out o = {0};
	o.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	o.info = o.png ? png_create_info_struct(o.png) : NULL;
	o.row = malloc((size_t)cairo_image_surface_get_width(sf) * 3);
	bool ok = o.png && o.info && o.row && rows_out(&o, sf, dpi, f);
	if (!ok)
		snprintf(err, errlen, "%s",
		         o.row ? "the PNG could not be written" : "out of memory");
	png_destroy_write_struct(o.png ? &o.png : NULL, o.info ? &o.info : NULL);
	free(o.row);
	return ok;
}
