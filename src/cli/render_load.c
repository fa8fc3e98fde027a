/*
 * Opening the renderer, figure and explorer modules on first use
 * (render_module.h, figure_module.h, tui_module.h).  Each exports one table whose first two members
 * are its ABI and the maglev version it was built for.
 */
#include "cli.h"
#include "figure_module.h"
#include "output.h"
#include "render_module.h"
#include "tui_module.h"

#include <dlfcn.h>
#include <elf.h>
#include <errno.h>
#include <fcntl.h>
#include <link.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef MG_MODULE_DIR
#define MG_MODULE_DIR "" /* not installed: only beside the program */
#endif
#ifndef MG_VERSION
#define MG_VERSION "unknown"
#endif

/* what every module's table starts with */
struct module_head {
	int abi;
	const char *version;
};

struct module_kind {
	const char *file, *symbol, *what; /* "maglev-render.so", "mg_render_module", "renderer" */
	int abi;
	const void *table; /* once opened */
	int failure;       /* the exit code when it is not: 1 missing or a library, 2 damaged */
};

/* The places to look: $MAGLEV_MODULE_DIR alone if it is set, else beside the program (a
 * build folder), then MG_MODULE_DIR (installed). */
static int candidates(const char *file, char out[3][MG_PATH_MAX])
{
	int n = 0;
	const char *env = getenv("MAGLEV_MODULE_DIR");
	if (env && *env) {
		snprintf(out[n++], MG_PATH_MAX, "%.*s/%s", MG_PATH_MAX / 2, env, file);
		return n;
	}
	char exe[MG_PATH_MAX];
	mg_self_exe(exe, sizeof exe, "");
	char *slash = strrchr(exe, '/');
	if (slash) {
		*slash = '\0';
		snprintf(out[n++], MG_PATH_MAX, "%.*s/%s", MG_PATH_MAX / 2, exe, file);
	}
	if (*MG_MODULE_DIR)
		snprintf(out[n++], MG_PATH_MAX, "%s/%s", MG_MODULE_DIR, file);
	return n;
}

/* ---- the module's ELF headers, read before the loader maps it ---- */

/* n bytes at off of fd; false if the file ends first */
static bool read_at(int fd, void *buf, size_t n, uint64_t off)
{
	ssize_t k = off <= (uint64_t)INT64_MAX ? pread(fd, buf, n, (off_t)off) : -1;
	return k == (ssize_t)n;
}

/* Whether [off, off + len) lies within size bytes (no overflow). */
static bool within(uint64_t off, uint64_t len, uint64_t size)
{
	return off <= size && len <= size - off;
}

/* The ELF header of this program, which a module must match (class, byte order, machine). */
static bool own_header(ElfW(Ehdr) * h)
{
	int fd = open("/proc/self/exe", O_RDONLY | O_CLOEXEC);
	bool ok = fd >= 0 && read_at(fd, h, sizeof *h, 0);
	if (fd >= 0)
		close(fd);
	return ok;
}

/* The header's fields against this machine's; why not, into why. */
static bool header_fits(const ElfW(Ehdr) * h, char *why, size_t n)
{
	ElfW(Ehdr) self;
	bool have_self = own_header(&self);
	if (memcmp(h->e_ident, ELFMAG, SELFMAG) != 0)
		snprintf(why, n, "not an ELF shared library");
	else if (h->e_ident[EI_CLASS] != (sizeof(void *) == 8 ? ELFCLASS64 : ELFCLASS32))
		snprintf(why, n, "built for %d-bit code, not this %d-bit maglev",
		         h->e_ident[EI_CLASS] == ELFCLASS64 ? 64 : 32, (int)(8 * sizeof(void *)));
	else if (have_self &&
	         (h->e_ident[EI_DATA] != self.e_ident[EI_DATA] || h->e_machine != self.e_machine))
		snprintf(why, n, "built for another machine (ELF machine %d, this one is %d)",
		         h->e_machine, self.e_machine);
	else if (h->e_type != ET_DYN)
		snprintf(why, n, "not a shared library (ELF type %d)", h->e_type);
	else if (h->e_phentsize != sizeof(ElfW(Phdr)) || h->e_phnum == 0)
		snprintf(why, n, "its ELF header is damaged (program headers)");
	else
		return true;
	return false;
}

static uint64_t max_u64(uint64_t a, uint64_t b)
{
	return a > b ? a : b;
}

/* Every PT_LOAD segment's bytes and the section header table within the file's size. */
static bool extent_fits(int fd, const ElfW(Ehdr) * h, uint64_t size, char *why, size_t n)
{
	/* what the headers say the file spans (saturating: a huge offset is "more than size") */
	uint64_t table = (uint64_t)h->e_phnum * sizeof(ElfW(Phdr));
	uint64_t need = within(h->e_phoff, table, size) ? 0 : max_u64(h->e_phoff, size) + table;
	for (int i = 0; !need && i < h->e_phnum; i++) {
		ElfW(Phdr) ph;
		if (!read_at(fd, &ph, sizeof ph, h->e_phoff + (uint64_t)i * sizeof ph))
			need = size + 1;
		else if (ph.p_type == PT_LOAD)
			need = max_u64(need, within(ph.p_offset, ph.p_filesz, size)
			                         ? 0
			                         : max_u64(ph.p_offset, size) + ph.p_filesz);
	}
	uint64_t sections = (uint64_t)h->e_shnum * h->e_shentsize;
	if (h->e_shoff && !within(h->e_shoff, sections, size))
		need = max_u64(need, max_u64(h->e_shoff, size) + sections);
	if (!need)
		return true;
	snprintf(why, n, "it is cut short: %llu bytes, where its ELF headers need %llu",
	         (unsigned long long)size, (unsigned long long)need);
	return false;
}

/* Whether the file at path is whole, by its own headers, and an ELF library of this
 * machine: a truncated one would be mapped past its end (SIGBUS at the first touch). */
static bool module_whole(const char *path, char *why, size_t n)
{
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	struct stat st;
	if (fd < 0 || fstat(fd, &st) != 0) {
		snprintf(why, n, "%s", strerror(errno));
		if (fd >= 0)
			close(fd);
		return false;
	}
	ElfW(Ehdr) h;
	bool ok;
	if (!read_at(fd, &h, sizeof h, 0)) {
		snprintf(why, n, "it is cut short: %lld bytes, less than an ELF header's %zu",
		         (long long)st.st_size, sizeof h);
		ok = false;
	} else {
		ok = header_fits(&h, why, n) && extent_fits(fd, &h, (uint64_t)st.st_size, why, n);
	}
	close(fd);
	return ok;
}

/* Why dlopen failed, in a user's words: a library the module needs, or the module itself. */
static void explain(const char *cmd, const struct module_kind *k, const char *path, const char *why)
{
	fprintf(stderr, "maglev %s: cannot load the %s %s: %s\n", cmd, k->what, path, why);
	static const struct {
		const char *lib, *package;
	} libs[] = {{"libOSMesa", "libosmesa6"},
	            {"libEGL", "libegl1"},
	            {"libpng", "libpng16-16"},
	            {"libfreetype", "libfreetype6"},
	            {"libcairo", "libcairo2"},
	            {"libpixman", "libpixman-1-0"},
	            {"libfontconfig", "libfontconfig1"},
	            {"libncursesw", "libncursesw6"},
	            {"libtinfo", "libtinfo6"}};
	for (size_t i = 0; i < sizeof libs / sizeof libs[0]; i++)
		if (strstr(why, libs[i].lib)) {
			fprintf(stderr, "  install its library: apt-get install %s\n",
			        libs[i].package);
			return;
		}
}

static const void *module_open(struct module_kind *k, const char *cmd)
{
	if (k->table)
		return k->table;
	char path[3][MG_PATH_MAX];
	int n = candidates(k->file, path);
	for (int i = 0; i < n; i++) {
		FILE *f = fopen(path[i], "rb");
		if (!f)
			continue;
		fclose(f);
		char damage[256];
		if (!module_whole(path[i], damage, sizeof damage)) {
			fprintf(stderr,
			        "maglev %s: the %s module %s is damaged: %s (reinstall maglev)\n",
			        cmd, k->what, path[i], damage);
			k->failure = MG_EXIT_USAGE;
			return NULL;
		}
		void *h = dlopen(path[i], RTLD_NOW | RTLD_LOCAL);
		if (!h) {
			const char *why = dlerror();
			explain(cmd, k, path[i], why ? why : "unknown error");
			return NULL;
		}
		const struct module_head *m = dlsym(h, k->symbol);
		if (!m || m->abi != k->abi || strcmp(m->version, MG_VERSION) != 0) {
			fprintf(stderr,
			        "maglev %s: %s is not the %s of this maglev %s (%s%s): reinstall "
			        "maglev\n",
			        cmd, path[i], k->what, MG_VERSION, m ? "version " : "no ",
			        m ? m->version : k->symbol);
			dlclose(h);
			return NULL;
		}
		k->table = m; /* kept open for the process */
		return m;
	}
	fprintf(stderr, "maglev %s: the %s module %s is missing: looked in", cmd, k->what, k->file);
	for (int i = 0; i < n; i++) {
		char *slash = strrchr(path[i], '/');
		fprintf(stderr, "%s %.*s", i ? "," : "", slash ? (int)(slash - path[i]) : 0,
		        path[i]);
	}
	fprintf(stderr, " (set MAGLEV_MODULE_DIR, or reinstall maglev)\n");
	return NULL;
}

#if MG_HAVE_RENDER
static struct module_kind render_kind = {
    "maglev-render.so", "mg_render_module", "renderer", MG_RENDER_ABI, NULL, MG_EXIT_IO};

const struct mg_render_module *mg_render_open(const char *cmd)
{
	return module_open(&render_kind, cmd);
}

int mg_cmd_render_lazy(int argc, char **argv)
{
	const struct mg_render_module *m = mg_render_open("render");
	return m ? m->render(argc, argv) : render_kind.failure;
}
#endif

#if MG_HAVE_FIGURES
static struct module_kind figure_kind = {
    "maglev-figure.so", "mg_figure_module", "figures", MG_FIGURE_ABI, NULL, MG_EXIT_IO};

int mg_cmd_plot_lazy(int argc, char **argv)
{
	const struct mg_figure_module *m = module_open(&figure_kind, "plot");
	return m ? m->plot(argc, argv) : figure_kind.failure;
}

int mg_plot_csv_lazy(const struct mg_plot_request *req)
{
	const struct mg_figure_module *m = module_open(&figure_kind, "plot");
	return m ? m->plot_csv(req) : figure_kind.failure;
}

int mg_figure_write_lazy(const struct mg_figure_request *req)
{
	const struct mg_figure_module *m = module_open(&figure_kind, req->cmd);
	return m ? m->figure(req) : figure_kind.failure;
}
#endif

#if MG_HAVE_TUI
static struct module_kind tui_kind = {
    "maglev-tui.so", "mg_tui_module", "explorer", MG_TUI_ABI, NULL, MG_EXIT_IO};

int mg_cmd_tui_lazy(int argc, char **argv)
{
	const struct mg_tui_module *m = module_open(&tui_kind, "tui");
	return m ? m->tui(argc, argv) : tui_kind.failure;
}
#endif
