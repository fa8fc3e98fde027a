/* What the fuzz targets share: the properties their messages must have. */
#ifndef MG_FUZZ_UTIL_H
#define MG_FUZZ_UTIL_H

#include <stdbool.h>

/* No control bytes, and every byte above 0x7f in a well-formed UTF-8 sequence. */
static inline bool printable_utf8(const char *text)
{
	const unsigned char *p = (const unsigned char *)text;
	while (*p) {
		int n = *p < 0x80             ? 1
		        : (*p & 0xe0) == 0xc0 ? 2
		        : (*p & 0xf0) == 0xe0 ? 3
		        : (*p & 0xf8) == 0xf0 ? 4
		                              : 0;
		if (n == 0 || (n == 1 && (*p < 0x20 || *p == 0x7f)))
			return false;
		for (int i = 1; i < n; i++)
			if ((p[i] & 0xc0) != 0x80)
				return false;
		p += n;
	}
	return true;
}

#endif
