/*
 * The OpenGL 3.3 core entry points the renderer uses, loaded at run time
 * through the back end's GetProcAddress into one table.  Nothing here is
 * linked from libGL, so OSMesa and EGL can live in one binary without the
 * link-order trap (a libGL ahead of libOSMesa sends every call nowhere).
 */
#ifndef MG_RENDER_GL_H
#define MG_RENDER_GL_H

#define GL_GLEXT_PROTOTYPES 0
#include <GL/glcorearb.h>

#include <stdbool.h>
#include <stddef.h>

/* X(TYPE, Name): glName of type PFNGL<TYPE>PROC. */
#define MG_GL_FUNCTIONS(X)                                                                         \
	X(GETSTRING, GetString)                                                                    \
	X(GETINTEGERV, GetIntegerv)                                                                \
	X(GETERROR, GetError)                                                                      \
	X(VIEWPORT, Viewport)                                                                      \
	X(SCISSOR, Scissor)                                                                        \
	X(CLEARCOLOR, ClearColor)                                                                  \
	X(CLEAR, Clear)                                                                            \
	X(ENABLE, Enable)                                                                          \
	X(DISABLE, Disable)                                                                        \
	X(CULLFACE, CullFace)                                                                      \
	X(FRONTFACE, FrontFace)                                                                    \
	X(BLENDFUNC, BlendFunc)                                                                    \
	X(DEPTHFUNC, DepthFunc)                                                                    \
	X(DEPTHMASK, DepthMask)                                                                    \
	X(FINISH, Finish)                                                                          \
	X(PIXELSTOREI, PixelStorei)                                                                \
	X(READPIXELS, ReadPixels)                                                                  \
	X(READBUFFER, ReadBuffer)                                                                  \
	X(CREATESHADER, CreateShader)                                                              \
	X(SHADERSOURCE, ShaderSource)                                                              \
	X(COMPILESHADER, CompileShader)                                                            \
	X(GETSHADERIV, GetShaderiv)                                                                \
	X(GETSHADERINFOLOG, GetShaderInfoLog)                                                      \
	X(DELETESHADER, DeleteShader)                                                              \
	X(CREATEPROGRAM, CreateProgram)                                                            \
	X(ATTACHSHADER, AttachShader)                                                              \
	X(LINKPROGRAM, LinkProgram)                                                                \
	X(GETPROGRAMIV, GetProgramiv)                                                              \
	X(GETPROGRAMINFOLOG, GetProgramInfoLog)                                                    \
	X(DELETEPROGRAM, DeleteProgram)                                                            \
	X(USEPROGRAM, UseProgram)                                                                  \
	X(GETUNIFORMLOCATION, GetUniformLocation)                                                  \
	X(UNIFORM1I, Uniform1i)                                                                    \
	X(UNIFORM1F, Uniform1f)                                                                    \
	X(UNIFORM1FV, Uniform1fv)                                                                  \
	X(UNIFORM2F, Uniform2f)                                                                    \
	X(UNIFORM3F, Uniform3f)                                                                    \
	X(UNIFORMMATRIX4FV, UniformMatrix4fv)                                                      \
	X(GENVERTEXARRAYS, GenVertexArrays)                                                        \
	X(BINDVERTEXARRAY, BindVertexArray)                                                        \
	X(DELETEVERTEXARRAYS, DeleteVertexArrays)                                                  \
	X(GENBUFFERS, GenBuffers)                                                                  \
	X(BINDBUFFER, BindBuffer)                                                                  \
	X(BUFFERDATA, BufferData)                                                                  \
	X(BUFFERSUBDATA, BufferSubData)                                                            \
	X(DELETEBUFFERS, DeleteBuffers)                                                            \
	X(VERTEXATTRIBPOINTER, VertexAttribPointer)                                                \
	X(ENABLEVERTEXATTRIBARRAY, EnableVertexAttribArray)                                        \
	X(DRAWARRAYS, DrawArrays)                                                                  \
	X(GENFRAMEBUFFERS, GenFramebuffers)                                                        \
	X(BINDFRAMEBUFFER, BindFramebuffer)                                                        \
	X(FRAMEBUFFERRENDERBUFFER, FramebufferRenderbuffer)                                        \
	X(CHECKFRAMEBUFFERSTATUS, CheckFramebufferStatus)                                          \
	X(DELETEFRAMEBUFFERS, DeleteFramebuffers)                                                  \
	X(GENRENDERBUFFERS, GenRenderbuffers)                                                      \
	X(BINDRENDERBUFFER, BindRenderbuffer)                                                      \
	X(RENDERBUFFERSTORAGE, RenderbufferStorage)                                                \
	X(RENDERBUFFERSTORAGEMULTISAMPLE, RenderbufferStorageMultisample)                          \
	X(DELETERENDERBUFFERS, DeleteRenderbuffers)                                                \
	X(BLITFRAMEBUFFER, BlitFramebuffer)                                                        \
	X(GENTEXTURES, GenTextures)                                                                \
	X(BINDTEXTURE, BindTexture)                                                                \
	X(TEXIMAGE2D, TexImage2D)                                                                  \
	X(TEXSUBIMAGE2D, TexSubImage2D)                                                            \
	X(TEXPARAMETERI, TexParameteri)                                                            \
	X(DELETETEXTURES, DeleteTextures)                                                          \
	X(ACTIVETEXTURE, ActiveTexture)

struct mg_gl {
#define MG_GL_FIELD(TYPE, name) PFNGL##TYPE##PROC name;
	MG_GL_FUNCTIONS(MG_GL_FIELD)
#undef MG_GL_FIELD
};

/* Looks up a GL or extension function by its full name ("glClear"). */
typedef void (*mg_gl_proc)(void);
typedef mg_gl_proc (*mg_gl_getproc_fn)(const char *name, void *user);

/**
 * Fills every entry of *gl through getproc.  Returns false and names the
 * first missing function in err when one cannot be found.
 */
bool mg_gl_load(struct mg_gl *gl, mg_gl_getproc_fn getproc, void *user, char *err, size_t errlen);

/**
 * Checks that a context is current and is at least OpenGL 3.3: reads
 * GL_VERSION (a NULL here is what a wrong link order or a dead context
 * gives).  Fills version (e.g. "4.5 (Core Profile) Mesa 22.3.6") or err.
 */
bool mg_gl_check_version(const struct mg_gl *gl, char *version, size_t vlen, char *err,
                         size_t errlen);

#endif
